//! The default implementations of the planner's stages (fig. 6.16): contact generators,
//! the gripper constraints, the heuristic force-closure test and the edge check. IK
//! ([`hand_kinematics::IkSolver`]), quality ([`ows_ellipsoid::OwsEvaluator`],
//! [`wrench::SphereEvaluator`]) and collision ([`collision::Checker`]) live in their own
//! crates.

use grasp::{Candidate, Contact, ContactGenerator, Friction, Grasp, GraspFilter, HandConfiguration};
use hand_kinematics::{Constraints, Hand, Tip};
use nalgebra::{Point3, Vector3};
use object::{Mesh, SharpEdges, SurfaceSampler};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

fn contact(s: &object::SurfaceSample) -> Result<Contact, String> {
    Contact::new(s.point.coords.into(), s.normal.into_inner().into()).map_err(|e| e.to_string())
}

/// Stage 1 as in the chapter: `k` contacts drawn independently and uniformly by area.
#[derive(Debug, Clone)]
pub struct SurfaceContacts {
    mesh: Arc<Mesh>,
    sampler: SurfaceSampler,
    contacts: usize,
}

impl SurfaceContacts {
    /// A generator of `contacts` contacts on `mesh`; `None` when the mesh has no area.
    pub fn new(mesh: Arc<Mesh>, contacts: usize) -> Option<Self> {
        let sampler = SurfaceSampler::new(&mesh)?;
        Some(Self { mesh, sampler, contacts })
    }
}

impl ContactGenerator for SurfaceContacts {
    fn generate(&self, seed: u64) -> Result<Candidate, String> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let contacts = (0..self.contacts)
            .map(|_| contact(&self.sampler.sample(&self.mesh, &mut rng)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Candidate { grasp: Grasp::new(contacts).map_err(|e| e.to_string())?, hint: None })
    }
}

/// Stage 1, driven by the hand: one contact per finger, in finger order, found by posing
/// the hand. The thumb's contact is uniform on the surface; a random joint vector and the
/// best of [`ROLLS`] random rolls about the surface normal pose the palm so that the
/// thumb's pad lies on it, facing in, with the palm outside (a rounded tip touches with a
/// random point of its cone; a spherical tip, which has no facing, pushes along the
/// normal toward the other fingertips, so that they reach round the object). Each other
/// finger then moves its own joints in [`CLOSE_STEPS`] steps along a straight line in joint space between two random joint
/// vectors, ordered so that every flexing joint closes ([`closing_directions`]), up to
/// `finger_tries` such lines, until its pad is within `snap` of the
/// surface and faces it within `snap_angle` (a rounded tip: within its cone); its contact
/// is the nearest surface point. The configuration found is the IK's starting point.
///
/// The contacts are random on the surface, but not uniform: they are where this hand's
/// fingertips land. [`SurfaceContacts`] is the chapter's uniform generator.
pub struct HandContacts {
    mesh: Arc<Mesh>,
    sampler: SurfaceSampler,
    collider: Arc<collision::ObjectCollider>,
    hand: Arc<Hand>,
    /// For each finger, the independent joints that move it alone.
    chains: Vec<Vec<usize>>,
    /// For each finger and chain joint, the sign of the motion that closes it
    /// ([`closing_directions`]).
    closing: Vec<Vec<i8>>,
    thumb: usize,
    /// Rejects poses that already collide (the collision stage's checker), part by
    /// part as the hand is placed.
    pub checker: Option<Arc<collision::Checker>>,
    /// For each finger, the links that lead to its tip alone.
    finger_links: Vec<Vec<bool>>,
    /// The links that lead to no finger or to several (the palm).
    palm_links: Vec<bool>,
    /// Joint vectors whose thumb pad faces the other fingertips (drawn at random for
    /// each palm pose; empty when the thumb has no pad, and then uniform vectors).
    postures: Vec<Vec<f64>>,
    /// Largest distance of a pad from the surface to snap it there, in m.
    pub snap: f64,
    /// Largest angle between a pad's normal and the inward surface normal, in rad (a
    /// rounded tip uses its own cone; default [`SNAP_ANGLE`]).
    pub snap_angle: f64,
    /// Palm poses tried per candidate.
    pub pose_tries: usize,
    /// Joint draws per finger and palm pose.
    pub finger_tries: usize,
    /// Steps of each closing motion.
    pub close_steps: usize,
    /// Skip contacts closer than this to a sharp edge (stage 5's test, applied while
    /// placing so that a finger is redrawn instead of the whole candidate).
    pub edges: Option<(Arc<SharpEdges>, f64)>,
    /// Skip contacts that break the sidecar's distances to the contacts already placed
    /// (stage 2's first test, likewise).
    pub constraints: Option<Constraints>,
    /// A finger's contact normal must make at least this angle's cosine with the thumb's:
    /// fingers oppose the thumb (0: at least 90° apart).
    pub oppose_cos: f64,
    /// The IK stage's solver: when a placed pad faces the surface more obliquely than it
    /// accepts, the hand is slid into a pose whose pads all face the surface, the
    /// contacts moving with the pads ([`hand_kinematics::IkSolver::slide`]). Without it
    /// candidates are returned as placed.
    pub ik: Option<Arc<hand_kinematics::IkSolver>>,
}

/// Joint vectors drawn uniformly within the limits (seeded) whose thumb pad normal points
/// at the other fingertips' centroid within [`OPPOSITION_ANGLE`]: the hand's opposing
/// postures, up to [`POSTURES`] of them from [`POSTURE_DRAWS`] draws.
pub fn opposition_postures(hand: &Hand, thumb: usize) -> Vec<Vec<f64>> {
    let Some(finger) = hand.fingers.get(thumb) else { return Vec::new() };
    let Some(normal) = finger.direction() else { return Vec::new() };
    if hand.fingers.len() < 2 {
        return Vec::new();
    }
    let cos = OPPOSITION_ANGLE.cos();
    let mut rng = ChaCha8Rng::seed_from_u64(0x6f70_706f_7365);
    let mut out = Vec::new();
    for _ in 0..POSTURE_DRAWS {
        let q = hand.model.random_configuration(&mut rng);
        let Ok(poses) = hand.model.forward(&q) else { continue };
        let tip = finger.tip_in_root(&poses);
        let others: Vector3<f64> = hand
            .fingers
            .iter()
            .enumerate()
            .filter(|&(f, _)| f != thumb)
            .map(|(_, f)| f.tip_in_root(&poses).coords)
            .sum::<Vector3<f64>>()
            / (hand.fingers.len() - 1) as f64;
        let facing = poses[finger.link].rotation * normal;
        if let Some(v) = (others - tip.coords).try_normalize(1e-9)
            && facing.dot(&v) >= cos
        {
            out.push(q);
            if out.len() >= POSTURES {
                break;
            }
        }
    }
    out
}

/// Largest angle between the thumb pad's normal and the direction to the other
/// fingertips in an opposing posture, in rad.
pub const OPPOSITION_ANGLE: f64 = 40.0 * std::f64::consts::PI / 180.0;

/// Opposing postures kept per hand.
pub const POSTURES: usize = 512;

/// Joint vectors drawn to find them.
pub const POSTURE_DRAWS: usize = 50_000;

/// For each finger, which links lead to its tip and to no other finger's; and which
/// links lead to none or to several (the palm).
pub fn link_owners(hand: &Hand) -> (Vec<Vec<bool>>, Vec<bool>) {
    let model = &hand.model;
    let n = model.links().len();
    let leads_to = |link: usize, mut l: usize| loop {
        if l == link {
            return true;
        }
        match model.links()[l].parent_joint {
            Some(j) => l = model.joints()[j].parent,
            None => return false,
        }
    };
    let owners: Vec<Vec<usize>> =
        (0..n).map(|l| (0..hand.fingers.len()).filter(|&f| leads_to(l, hand.fingers[f].link)).collect()).collect();
    let fingers = (0..hand.fingers.len()).map(|f| owners.iter().map(|o| o[..] == [f]).collect()).collect();
    let palm = owners.iter().map(|o| o.len() != 1).collect();
    (fingers, palm)
}

/// The independent joints (indices into the joint vector) on each finger's chain and on
/// no other finger's.
pub fn finger_chains(hand: &Hand) -> Vec<Vec<usize>> {
    let model = &hand.model;
    let paths: Vec<Vec<usize>> = hand.fingers.iter().map(|f| model.joints_above(f.link)).collect();
    let leader = |j: usize| model.joints()[j].mimic.map_or(j, |m| m.joint);
    paths
        .iter()
        .enumerate()
        .map(|(f, p)| {
            model
                .dofs()
                .iter()
                .enumerate()
                .filter(|&(_, &j)| {
                    let on = |p: &Vec<usize>| p.iter().any(|&x| leader(x) == j);
                    on(p) && paths.iter().enumerate().all(|(g, other)| g == f || !on(other))
                })
                .map(|(k, _)| k)
                .collect()
        })
        .collect()
}

/// For each finger and each joint of its chain (as [`finger_chains`] lists them), the
/// sign of the joint motion that closes the finger: `1` when increasing the joint value
/// moves the fingertip toward the thumb's (the thumb's toward the other fingertips'
/// centroid), `−1` when decreasing it does, `0` when neither dominates (an abduction
/// joint). Estimated from the fingertip Jacobian over `postures` (or over
/// [`CLOSING_SAMPLES`] seeded random joint vectors when there are none), a joint counting
/// as closing when its mean motion toward that target is at least [`CLOSING_BIAS`] of its
/// mean absolute motion. With one finger nothing closes.
pub fn closing_directions(hand: &Hand, thumb: usize, chains: &[Vec<usize>], postures: &[Vec<f64>]) -> Vec<Vec<i8>> {
    let model = &hand.model;
    let n = hand.fingers.len();
    if n < 2 {
        return chains.iter().map(|c| vec![0; c.len()]).collect();
    }
    let samples: Vec<Vec<f64>> = if postures.is_empty() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x0063_6c6f_7365);
        (0..CLOSING_SAMPLES).map(|_| model.random_configuration(&mut rng)).collect()
    } else {
        postures.iter().take(CLOSING_SAMPLES).cloned().collect()
    };
    let mut toward = vec![vec![0.0f64; model.n_dofs()]; n];
    let mut magnitude = vec![vec![0.0f64; model.n_dofs()]; n];
    for q in &samples {
        let Ok(poses) = model.forward(q) else { continue };
        let tips: Vec<Point3<f64>> = hand.fingers.iter().map(|f| f.tip_in_root(&poses)).collect();
        let others =
            |f: usize| (0..n).filter(|&g| g != f).map(|g| tips[g].coords).sum::<Vector3<f64>>() / (n - 1).max(1) as f64;
        for (f, finger) in hand.fingers.iter().enumerate() {
            // A finger closes toward the thumb, the thumb toward the other fingertips.
            let target = if f != thumb { tips[thumb].coords } else { others(f) };
            let Some(inward) = (target - tips[f].coords).try_normalize(1e-9) else { continue };
            let jac = model.jacobian_at(&poses, finger.link, &finger.tip_point());
            for &d in &chains[f] {
                let v = Vector3::new(jac[(0, d)], jac[(1, d)], jac[(2, d)]);
                toward[f][d] += v.dot(&inward);
                magnitude[f][d] += v.norm();
            }
        }
    }
    chains
        .iter()
        .enumerate()
        .map(|(f, chain)| {
            chain
                .iter()
                .map(|&d| {
                    let (t, m) = (toward[f][d], magnitude[f][d]);
                    if m > 0.0 && t >= CLOSING_BIAS * m {
                        1
                    } else if m > 0.0 && t <= -CLOSING_BIAS * m {
                        -1
                    } else {
                        0
                    }
                })
                .collect()
        })
        .collect()
}

/// Joint vectors [`closing_directions`] averages over.
pub const CLOSING_SAMPLES: usize = 128;

/// The share of a joint's mean fingertip motion that must point toward the finger's
/// target (the thumb, or for the thumb the other fingertips) for the joint to count as
/// closing (dimensionless).
pub const CLOSING_BIAS: f64 = 0.25;

impl HandContacts {
    /// A generator for `hand` on `mesh` (set `checker` to skip poses that already
    /// collide); `None` when the mesh has no area.
    pub fn new(mesh: Arc<Mesh>, collider: Arc<collision::ObjectCollider>, hand: Arc<Hand>) -> Option<Self> {
        let sampler = SurfaceSampler::new(&mesh)?;
        let chains = finger_chains(&hand);
        let thumb = hand.fingers.iter().position(|f| f.spec.thumb).unwrap_or(0);
        let (finger_links, palm_links) = link_owners(&hand);
        let postures = opposition_postures(&hand, thumb);
        let closing = closing_directions(&hand, thumb, &chains, &postures);
        Some(Self {
            closing,
            postures,
            finger_links,
            palm_links,
            mesh,
            sampler,
            collider,
            hand,
            chains,
            thumb,
            checker: None,
            snap: 0.01,
            snap_angle: SNAP_ANGLE,
            pose_tries: 24,
            finger_tries: 48,
            close_steps: CLOSE_STEPS,
            oppose_cos: 0.0,
            ik: None,
            edges: None,
            constraints: None,
        })
    }

    /// Where finger `f`'s pad is and faces, in the object frame.
    fn pad(
        &self,
        f: usize,
        poses: &[nalgebra::Isometry3<f64>],
        palm: &nalgebra::Isometry3<f64>,
    ) -> (nalgebra::Point3<f64>, Option<Vector3<f64>>) {
        let finger = &self.hand.fingers[f];
        let p = palm * finger.tip_in_root(poses);
        (p, finger.direction().map(|d| palm.rotation * (poses[finger.link].rotation * d)))
    }

    /// Snaps finger `f` to the surface, or `None` when its pad is too far or askew; with
    /// the pad's signed clearance from the surface, in m.
    fn snap_finger(
        &self,
        f: usize,
        poses: &[nalgebra::Isometry3<f64>],
        palm: &nalgebra::Isometry3<f64>,
    ) -> (Option<(Contact, f64, f64)>, f64) {
        let (p, n) = self.pad(f, poses, palm);
        let finger = &self.hand.fingers[f];
        let radius = finger.tip_offset();
        // Farther than this, the pad is neither snapped nor deep inside: a sweep step moves
        // it far less than twice this, so it cannot jump from outside to deep inside.
        let Some((q, normal, sd)) = self.collider.closest_within(&p, FAR + radius) else {
            return (None, f64::INFINITY);
        };
        let clearance = sd - radius;
        if clearance.abs() > self.snap || clearance < -SNAP_INSIDE {
            return (None, clearance);
        }
        let angle = match n {
            Some(n) => n.dot(&-normal).clamp(-1.0, 1.0).acos(),
            None => 0.0,
        };
        if angle > finger.cone(self.snap_angle) {
            return (None, clearance);
        }
        (Contact::new(q.coords.into(), normal.into()).ok().map(|c| (c, clearance.abs(), angle)), clearance)
    }
}

impl HandContacts {
    /// Does a contact keep its distance from the sharp edges and from the contacts
    /// already placed?
    fn acceptable(&self, c: &Contact, placed: &[Contact]) -> bool {
        if let Some((edges, min)) = &self.edges
            && edges.distance(&c.point()) < *min
        {
            return false;
        }
        match &self.constraints {
            Some(k) => placed.iter().all(|p| {
                let d = (p.point() - c.point()).norm();
                d >= k.min_contact_distance && d <= k.max_contact_distance
            }),
            None => true,
        }
    }

    /// Are the links in `links` clear of the object with the hand at `q` and `palm`
    /// (contacts `placed` made by `fingers`)? Always true without a checker.
    fn clear(
        &self,
        placed: &[Contact],
        fingers: &[usize],
        q: &[f64],
        palm: &nalgebra::Isometry3<f64>,
        links: &[bool],
    ) -> bool {
        let Some(checker) = &self.checker else { return true };
        let Ok(grasp) = Grasp::new(placed.to_vec()) else { return false };
        let c = HandConfiguration {
            object_from_palm: *palm,
            joints: q.to_vec(),
            assignment: fingers.to_vec(),
            position_residual: 0.0,
            normal_residual: 0.0,
        };
        matches!(checker.is_clear_on(&grasp, &c, links), Ok(true))
    }

    /// Closes finger `f`: its own joints move on a straight line in joint space from
    /// the current values to `to`, in `close_steps` steps; the finger stops where its pad
    /// first comes within `snap` of the surface facing it, and fails if the pad goes into
    /// the object first or never gets there.
    fn close_finger(
        &self,
        f: usize,
        q: &mut [f64],
        to: &[f64],
        palm: &nalgebra::Isometry3<f64>,
    ) -> Result<Option<(Contact, f64, f64)>, String> {
        let model = &self.hand.model;
        let chain = &self.chains[f];
        let from: Vec<f64> = chain.iter().map(|&d| q[d]).collect();
        let steps = self.close_steps.max(1);
        // The last pad point asked about and its clearance: the clearance is 1-Lipschitz,
        // so while the pad stays within `|clearance| − snap` of that point it can neither
        // snap nor cross the surface, and the step needs no distance query.
        let mut last: Option<(Point3<f64>, f64)> = None;
        // Only this finger's joints move: its fingertip's chain is all that needs updating.
        let mut poses = model.forward(q).map_err(|e| e.to_string())?;
        let link = self.hand.fingers[f].link;
        for step in 0..=steps {
            let t = step as f64 / steps as f64;
            for (c, &d) in chain.iter().enumerate() {
                q[d] = from[c] + t * (to[c] - from[c]);
            }
            model.update_chain(q, &mut poses, link).map_err(|e| e.to_string())?;
            let p = self.pad(f, &poses, palm).0;
            let settled = last.is_some_and(|(p0, c0)| (p - p0).norm() < c0.abs() - self.snap);
            if !settled {
                match self.snap_finger(f, &poses, palm) {
                    (Some(hit), _) => return Ok(Some(hit)),
                    (None, clearance) if clearance < -SNAP_INSIDE => return Ok(None),
                    (None, clearance) => last = Some((p, clearance.min(FAR))),
                }
            }
            if chain.is_empty() {
                break;
            }
        }
        Ok(None)
    }

    /// Does a pad of `hint` face its contact more obliquely than the IK's tolerance less
    /// its margin, so that the IK, which keeps the contacts where they are, would have to
    /// turn it in place?
    fn oblique(&self, ik: &hand_kinematics::IkSolver, grasp: &Grasp, hint: &HandConfiguration) -> bool {
        let tolerance = ik.config().normal_tolerance;
        let Ok(poses) = self.hand.model.forward(&hint.joints) else { return false };
        grasp.contacts().iter().zip(&hint.assignment).any(|(c, &f)| {
            let finger = &self.hand.fingers[f];
            let cone = finger.cone(tolerance);
            let limit = cone - hand_kinematics::NORMAL_MARGIN.min(0.5 * cone);
            finger.miss(&poses, &hint.object_from_palm, c).1 > limit
        })
    }

    /// Slides the hand from `hint` until every pad reaches the surface facing it within the
    /// IK's tolerance ([`hand_kinematics::IkSolver::slide`] onto the contacts' tangent
    /// planes, then the contacts moved to the surface points nearest the pads, up to
    /// [`SLIDE_ROUNDS`] times); `None` when it does not get there.
    fn slide(
        &self,
        ik: &hand_kinematics::IkSolver,
        mut grasp: Grasp,
        mut hint: HandConfiguration,
    ) -> Result<Option<Candidate>, String> {
        let tolerance = ik.config().normal_tolerance;
        let reach = ik.config().position_tolerance;
        for _ in 0..SLIDE_ROUNDS {
            let Some(slid) = ik.slide(grasp.contacts(), &hint) else { return Ok(None) };
            let poses = self.hand.model.forward(&slid.joints).map_err(|e| e.to_string())?;
            let mut contacts = Vec::with_capacity(hint.assignment.len());
            let (mut gap, mut angle, mut beyond) = (0.0f64, 0.0f64, false);
            for &f in &slid.assignment {
                let finger = &self.hand.fingers[f];
                let (p, n) = self.pad(f, &poses, &slid.object_from_palm);
                let Some((q, normal, sd)) = self.collider.closest_within(&p, FAR + finger.tip_offset()) else {
                    return Ok(None);
                };
                let a = n.map_or(0.0, |n| n.dot(&-normal).clamp(-1.0, 1.0).acos());
                gap = gap.max((sd - finger.tip_offset()).abs());
                angle = angle.max(a);
                // Each tip against its own cone: a pad's tolerance, a rounded tip's cone.
                beyond = beyond || a > finger.cone(tolerance);
                let Ok(c) = Contact::new(q.coords.into(), normal.into()) else { return Ok(None) };
                contacts.push(c);
            }
            // The contacts moved: they must still keep away from the edges and from each
            // other as the placed ones did.
            if !contacts.iter().enumerate().all(|(i, c)| self.acceptable(c, &contacts[..i])) {
                return Ok(None);
            }
            grasp = Grasp::new(contacts).map_err(|e| e.to_string())?;
            hint = HandConfiguration { position_residual: gap, normal_residual: angle, ..slid };
            if gap <= reach && !beyond {
                return Ok(Some(Candidate { grasp, hint: Some(hint) }));
            }
        }
        Ok(None)
    }
}

/// Rounds of the hand-driven generator's slide ([`hand_kinematics::IkSolver::slide`]):
/// on a flat face the first lands the pads on the surface; on a curved one each round
/// leaves them off it by about the square of the last round's slide over the radius of
/// curvature.
pub const SLIDE_ROUNDS: usize = 4;

/// The default largest angle between a pad's normal and the inward surface normal for the
/// generator to snap the pad to the surface, in rad (45°). A pad placed more obliquely
/// than the IK accepts (15°) is then slid onto the surface
/// ([`hand_kinematics::IkSolver::slide`]). With 30°, the Barrett-like hand found a grasp on
/// the cone in 1 of 10 seeds (5 s each) and with 45° in 8; its first-grasp medians fell
/// on seven of the nine bundled objects (`docs/benchmarks.md`).
pub const SNAP_ANGLE: f64 = std::f64::consts::FRAC_PI_4;

/// Beyond this distance from the surface a pad counts as far, in m.
pub const FAR: f64 = 0.03;

/// Steps of a finger's closing motion in [`HandContacts`].
pub const CLOSE_STEPS: usize = 16;

/// A pad deeper than this inside the object is not snapped (the finger would be
/// reaching through it), in m.
pub const SNAP_INSIDE: f64 = 0.002;

/// Rolls about the thumb contact's normal tried per palm pose in [`HandContacts`].
pub const ROLLS: usize = 8;

/// How much a fingertip's depth across the object from the thumb (m) counts against its
/// distance from the surface (m) when choosing the roll.
pub const OPPOSITION_WEIGHT: f64 = 2.0;

/// Of those, the best this many by fingertip distance are checked for collision.
pub const ROLL_CHECKS: usize = 3;

impl ContactGenerator for HandContacts {
    fn generate(&self, seed: u64) -> Result<Candidate, String> {
        use nalgebra::{Isometry3, Translation3, UnitQuaternion};
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let model = &self.hand.model;
        let limits = model.limits();
        let k = self.hand.fingers.len();
        let thumb = &self.hand.fingers[self.thumb];
        for _ in 0..self.pose_tries {
            let s = self.sampler.sample(&self.mesh, &mut rng);
            let n0 = s.normal.into_inner();
            let thumb_contact = Contact::new(s.point.coords.into(), n0.into()).map_err(|e| e.to_string())?;
            if !self.acceptable(&thumb_contact, &[]) {
                continue;
            }
            let mut q = if self.postures.is_empty() {
                model.random_configuration(&mut rng)
            } else {
                self.postures[rng.random_range(0..self.postures.len())].clone()
            };
            let poses = model.forward(&q).map_err(|e| e.to_string())?;
            let tip = thumb.tip_in_root(&poses);
            // The thumb's direction in the palm frame; a rounded tip touches with a random
            // point of its cone (uniform by area for a small cone); a sphere pushes toward
            // the other fingertips, so that they reach round the object.
            let toward_others = || {
                let others: Vector3<f64> = (0..k)
                    .filter(|&f| f != self.thumb)
                    .map(|f| self.hand.fingers[f].tip_in_root(&poses).coords)
                    .sum::<Vector3<f64>>()
                    / (k - 1).max(1) as f64;
                (others - tip.coords).try_normalize(1e-9)
            };
            let aim = thumb.direction().map(|d| {
                let a = poses[thumb.link].rotation * d;
                match thumb.spec.tip {
                    Tip::Rounded { cone, .. } => {
                        let side = crate::render::perpendicular(&a);
                        let azimuth =
                            UnitQuaternion::from_scaled_axis(a * rng.random_range(0.0..std::f64::consts::TAU));
                        let tilt = cone * rng.random_range(0.0f64..1.0).sqrt();
                        UnitQuaternion::from_scaled_axis(azimuth * side * tilt) * a
                    }
                    _ => a,
                }
            });
            let aim = aim.or_else(|| if k > 1 { toward_others() } else { None });
            let target = s.point + n0 * thumb.tip_offset();
            let place = |roll: f64| -> Isometry3<f64> {
                let roll = UnitQuaternion::from_scaled_axis(n0 * roll);
                let rotation = match aim {
                    Some(a) => {
                        let align = UnitQuaternion::rotation_between(&a, &-n0).unwrap_or_else(|| {
                            UnitQuaternion::from_scaled_axis(crate::render::perpendicular(&a) * std::f64::consts::PI)
                        });
                        roll * align
                    }
                    None => roll * UnitQuaternion::rotation_between(&Vector3::z(), &n0).unwrap_or_default(),
                };
                Isometry3::from_parts(Translation3::from(target.coords - rotation * tip.coords), rotation)
            };
            // Of a few rolls about the normal, keep the one whose other fingertips are
            // nearest the surface among those whose palm and thumb are clear.
            let mut rolls: Vec<(f64, Isometry3<f64>)> = Vec::with_capacity(ROLLS);
            for _ in 0..ROLLS {
                let palm = place(rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
                if self.collider.signed_distance(&Point3::from(palm.translation.vector)) < 0.0 {
                    continue;
                }
                let others: Vec<(Point3<f64>, f64)> = (0..k)
                    .filter(|&f| f != self.thumb)
                    .map(|f| (self.pad(f, &poses, &palm).0, self.hand.fingers[f].tip_offset()))
                    .collect();
                let near: f64 =
                    others.iter().map(|(p, offset)| (self.collider.signed_distance(p) - offset).abs()).sum();
                // Fingers across the object from the thumb oppose it.
                let across: f64 =
                    others.iter().map(|(p, _)| (p - s.point).dot(&-n0)).sum::<f64>() / others.len().max(1) as f64;
                rolls.push((near - OPPOSITION_WEIGHT * across.clamp(0.0, 0.1), palm));
            }
            rolls.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mask: Vec<bool> = self.palm_links.iter().zip(&self.finger_links[self.thumb]).map(|(_, b)| *b).collect();
            let Some(palm) = rolls
                .iter()
                .take(ROLL_CHECKS)
                .map(|(_, palm)| *palm)
                .find(|palm| self.clear(&[thumb_contact], &[self.thumb], &q, palm, &mask))
            else {
                continue;
            };

            let mut contacts: Vec<Option<Contact>> = vec![None; k];
            contacts[self.thumb] = Some(thumb_contact);
            let (mut placed, mut fingers) = (vec![thumb_contact], vec![self.thumb]);
            let (mut worst_gap, mut worst_angle) = (0.0f64, 0.0f64);
            let mut all = true;
            for f in (0..k).filter(|&f| f != self.thumb) {
                let mut found = None;
                for _ in 0..self.finger_tries {
                    let mut draw = || -> Vec<f64> {
                        self.chains[f]
                            .iter()
                            .map(|&d| {
                                let (lo, hi) = limits[d];
                                if lo.is_finite() && hi.is_finite() {
                                    rng.random_range(lo..=hi)
                                } else {
                                    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
                                }
                            })
                            .collect()
                    };
                    // Each closing joint moves in its closing direction.
                    let (mut open, mut closed) = (draw(), draw());
                    for (c, &sign) in self.closing[f].iter().enumerate() {
                        if (sign > 0 && open[c] > closed[c]) || (sign < 0 && open[c] < closed[c]) {
                            std::mem::swap(&mut open[c], &mut closed[c]);
                        }
                    }
                    for (c, &d) in self.chains[f].iter().enumerate() {
                        q[d] = open[c];
                    }
                    if let Some(hit) = self.close_finger(f, &mut q, &closed, &palm)?
                        && hit.0.normal().dot(&n0) <= self.oppose_cos
                        && self.acceptable(&hit.0, &placed)
                    {
                        placed.push(hit.0);
                        fingers.push(f);
                        if self.clear(&placed, &fingers, &q, &palm, &self.finger_links[f]) {
                            found = Some(hit);
                            break;
                        }
                        placed.pop();
                        fingers.pop();
                    }
                }
                match found {
                    Some((c, gap, angle)) => {
                        contacts[f] = Some(c);
                        worst_gap = worst_gap.max(gap);
                        worst_angle = worst_angle.max(angle);
                    }
                    None => {
                        all = false;
                        break;
                    }
                }
            }
            if !all {
                continue;
            }
            let grasp = Grasp::new(contacts.into_iter().map(|c| c.expect("every finger placed")).collect())
                .map_err(|e| e.to_string())?;
            let hint = HandConfiguration {
                object_from_palm: palm,
                joints: q,
                assignment: (0..k).collect(),
                position_residual: worst_gap,
                normal_residual: worst_angle,
            };
            if let Some(ik) = &self.ik
                && self.oblique(ik, &grasp, &hint)
                && let Some(slid) = self.slide(ik, grasp.clone(), hint.clone())?
            {
                return Ok(slid);
            }
            return Ok(Candidate { grasp, hint: Some(hint) });
        }
        let widest = self.hand.fingers.iter().map(|f| f.cone(self.snap_angle)).fold(0.0, f64::max);
        Err(format!(
            "no palm pose in {} put every fingertip within {:.0} mm of the surface, facing it within {:.0}°",
            self.pose_tries,
            self.snap * 1e3,
            widest.to_degrees()
        ))
    }
}

/// Stage 2: the gripper constraints — the sidecar's smallest and largest contact
/// distance.
#[derive(Debug, Clone)]
pub struct GripperConstraints {
    /// The sidecar's distances.
    pub constraints: Constraints,
}

impl GraspFilter for GripperConstraints {
    fn test(&self, grasp: &Grasp) -> Result<(), String> {
        let c = &self.constraints;
        let contacts = grasp.contacts();
        for (i, a) in contacts.iter().enumerate() {
            for (j, b) in contacts.iter().enumerate().skip(i + 1) {
                let d = (a.point() - b.point()).norm();
                if d < c.min_contact_distance || d > c.max_contact_distance {
                    return Err(format!(
                        "contacts {i} and {j} are {:.1} mm apart; the hand allows {:.1}–{:.1} mm",
                        d * 1e3,
                        c.min_contact_distance * 1e3,
                        c.max_contact_distance * 1e3
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Points closer than this to a common line count as collinear, in m.
pub const COLLINEAR_TOLERANCE: f64 = 1e-6;

/// Stage 3: a fast *necessary* test for force closure, in the spirit of the chapter's
/// \[40\]. A grasp fails it only with a proof that it is not force closure:
///
/// - all contact points on one line: no contact force has a torque about that line
///   (point contacts only: soft fingers twist about their normals);
/// - a direction `u` with `n_i · u ≥ sin(atan μ)` for every outward normal: every force
///   in every friction cone then has `f · u ≤ 0`, so the grasp cannot push along `u`.
///   The directions tried are the normals' mean, each normal and each pair's bisector.
///
/// It never rejects a force-closure grasp (each rejection carries its proof); it lets
/// through some that are not, which the quality stage then refuses.
#[derive(Debug, Clone, Copy)]
pub struct ConeHeuristic {
    /// The friction coefficient of the cones.
    pub friction: Friction,
}

impl ConeHeuristic {
    fn separating(&self, normals: &[Vector3<f64>]) -> Option<Vector3<f64>> {
        let s = self.friction.half_angle().sin();
        let holds = |u: &Vector3<f64>| normals.iter().all(|n| n.dot(u) >= s);
        let mut candidates: Vec<Vector3<f64>> = vec![normals.iter().sum()];
        candidates.extend(normals.iter().copied());
        for (i, a) in normals.iter().enumerate() {
            for b in &normals[i + 1..] {
                candidates.push(a + b);
            }
        }
        candidates.into_iter().filter_map(|u| u.try_normalize(1e-12)).find(holds)
    }
}

impl GraspFilter for ConeHeuristic {
    fn test(&self, grasp: &Grasp) -> Result<(), String> {
        let c = grasp.contacts();
        let p0 = c[0].point();
        let far = c.iter().map(|x| x.point() - p0).max_by(|a, b| a.norm().total_cmp(&b.norm()));
        let collinear = match far.and_then(|d| d.try_normalize(1e-12)) {
            None => true,
            Some(axis) => c.iter().all(|x| {
                let v = x.point() - p0;
                (v - axis * v.dot(&axis)).norm() <= COLLINEAR_TOLERANCE
            }),
        };
        // Soft fingers resist the twist about the line by their torsional friction.
        if collinear && self.friction.torsion() == 0.0 {
            return Err(format!(
                "the {} contact points lie on one line: no torque about it (point contacts need 3 off a line)",
                c.len()
            ));
        }
        let normals: Vec<Vector3<f64>> = c.iter().map(|x| x.normal().into_inner()).collect();
        match self.separating(&normals) {
            Some(u) => Err(format!(
                "every outward normal is within {:.1}° of [{:.2}, {:.2}, {:.2}]: no force along it (μ = {})",
                90.0 - self.friction.half_angle().to_degrees(),
                u.x,
                u.y,
                u.z,
                self.friction.mu()
            )),
            None => Ok(()),
        }
    }
}

/// Stage 5: contacts closer than `min_distance` (m) to a sharp edge are not robust.
#[derive(Debug, Clone)]
pub struct EdgeCheck {
    /// The object's sharp edges.
    pub edges: Arc<SharpEdges>,
    /// The smallest distance from an edge, in m.
    pub min_distance: f64,
}

impl GraspFilter for EdgeCheck {
    fn test(&self, grasp: &Grasp) -> Result<(), String> {
        for (i, c) in grasp.contacts().iter().enumerate() {
            let d = self.edges.distance(&c.point());
            if d < self.min_distance {
                return Err(format!(
                    "contact {i} is {:.1} mm from a sharp edge; the minimum is {:.1} mm",
                    d * 1e3,
                    self.min_distance * 1e3
                ));
            }
        }
        Ok(())
    }
}
