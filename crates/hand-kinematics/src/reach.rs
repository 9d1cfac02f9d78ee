//! What pairs of fingertips can reach together: the range of their distance and of the
//! angle between their pads, sampled over the joint space once per hand.
//!
//! A grasp whose contact `i` goes to finger `i` is out of reach when two contacts are
//! farther apart (or closer) than their fingertips ever get, or when their normals make
//! an angle the two pads cannot make within the IK's normal tolerance. The planner uses
//! it as a gripper constraint and to draw contacts the hand can reach.

use crate::{Finger, Hand, Tip};
use grasp::Contact;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The sampled ranges of one pair of fingers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairReach {
    /// Smallest and largest distance between the two tip points, in m.
    pub distance: (f64, f64),
    /// Smallest and largest angle between the two pads' normals, in rad (`None` when a
    /// finger has a spherical tip, which touches with any normal).
    pub normal_angle: Option<(f64, f64)>,
}

/// The pairwise reach of a hand's fingers, widened by margins.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerReach {
    fingers: usize,
    pairs: Vec<PairReach>,
    names: Vec<String>,
}

fn pad_normal(f: &Finger) -> Option<Vector3<f64>> {
    match f.spec.tip {
        Tip::Pad { normal, .. } => Some(Vector3::from(normal).normalize()),
        Tip::Sphere { .. } => None,
    }
}

impl FingerReach {
    /// Samples `samples` joint vectors uniformly within the limits (seeded), then widens
    /// each distance range by `distance_margin` (m) on both sides and each angle range by
    /// `angle_margin` (rad). The ranges are sampled, so a contact pair at the very edge of
    /// the true range may be refused; the margins make that rare.
    pub fn new(hand: &Hand, samples: usize, seed: u64, distance_margin: f64, angle_margin: f64) -> Self {
        let n = hand.fingers.len();
        let empty = PairReach { distance: (f64::INFINITY, f64::NEG_INFINITY), normal_angle: None };
        let mut pairs = vec![empty; n * n];
        let normals: Vec<Option<Vector3<f64>>> = hand.fingers.iter().map(pad_normal).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..samples.max(1) {
            let q = hand.model.random_configuration(&mut rng);
            let Ok(poses) = hand.model.forward(&q) else { continue };
            let tips: Vec<_> = hand.fingers.iter().map(|f| f.tip_in_root(&poses)).collect();
            let pads: Vec<Option<Vector3<f64>>> =
                hand.fingers.iter().zip(&normals).map(|(f, n)| n.map(|n| poses[f.link].rotation * n)).collect();
            for a in 0..n {
                for b in 0..n {
                    let p = &mut pairs[a * n + b];
                    let d = (tips[a] - tips[b]).norm();
                    p.distance = (p.distance.0.min(d), p.distance.1.max(d));
                    if let (Some(x), Some(y)) = (pads[a], pads[b]) {
                        let angle = x.dot(&y).clamp(-1.0, 1.0).acos();
                        let (lo, hi) = p.normal_angle.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
                        p.normal_angle = Some((lo.min(angle), hi.max(angle)));
                    }
                }
            }
        }
        for p in &mut pairs {
            p.distance = ((p.distance.0 - distance_margin).max(0.0), p.distance.1 + distance_margin);
            p.normal_angle = p
                .normal_angle
                .map(|(lo, hi)| ((lo - angle_margin).max(0.0), (hi + angle_margin).min(std::f64::consts::PI)));
        }
        Self { fingers: n, pairs, names: hand.fingers.iter().map(|f| f.spec.name.clone()).collect() }
    }

    /// The ranges of fingers `a` and `b` (sidecar order).
    pub fn pair(&self, a: usize, b: usize) -> &PairReach {
        &self.pairs[a * self.fingers + b]
    }

    /// Can fingers `a` and `b` touch contacts `ca` and `cb` together? The normals are
    /// the contacts' outward normals; the pads face along their reverse, so the angle
    /// between the two is the angle between the pads.
    pub fn check(&self, a: usize, ca: &Contact, b: usize, cb: &Contact) -> Result<(), String> {
        let p = self.pair(a, b);
        let d = (ca.point() - cb.point()).norm();
        if d < p.distance.0 || d > p.distance.1 {
            return Err(format!(
                "{} and {} contacts {:.1} mm apart; their fingertips reach {:.1}–{:.1} mm",
                self.names[a],
                self.names[b],
                d * 1e3,
                p.distance.0 * 1e3,
                p.distance.1 * 1e3
            ));
        }
        if let Some((lo, hi)) = p.normal_angle {
            let angle = ca.normal().dot(&cb.normal()).clamp(-1.0, 1.0).acos();
            if angle < lo || angle > hi {
                return Err(format!(
                    "{} and {} normals {:.0}° apart; their pads make {:.0}–{:.0}°",
                    self.names[a],
                    self.names[b],
                    angle.to_degrees(),
                    lo.to_degrees(),
                    hi.to_degrees()
                ));
            }
        }
        Ok(())
    }

    /// [`Self::check`] for every pair of a grasp whose contact `i` is finger `i`.
    pub fn check_all(&self, contacts: &[Contact]) -> Result<(), String> {
        if contacts.len() > self.fingers {
            return Err(format!("{} contacts for {} fingers", contacts.len(), self.fingers));
        }
        for (a, ca) in contacts.iter().enumerate() {
            for (b, cb) in contacts.iter().enumerate().skip(a + 1) {
                self.check(a, ca, b, cb)?;
            }
        }
        Ok(())
    }
}
