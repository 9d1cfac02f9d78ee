//! The hand sidecar, `hand.toml`: what the URDF does not say about a hand.

use crate::{Error, HandModel};
use nalgebra::{Isometry3, Point3, Vector3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The contact geometry of a fingertip, in its tip link's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Tip {
    /// A contact point on a pad: the point in m, the pad's outward normal and radius.
    Pad { point: [f64; 3], normal: [f64; 3], radius: f64 },
    /// A spherical tip: its centre in m and radius; the contact is where the object's
    /// normal meets the sphere, anywhere on it.
    Sphere { center: [f64; 3], radius: f64 },
    /// A rounded fingertip: a sphere (centre and radius in m) that may touch the object
    /// only within `cone` (rad) of the direction `normal`, e.g. the palmar quarter of a
    /// finger's end cap. The contact is where the object's normal meets the sphere.
    Rounded { center: [f64; 3], radius: f64, normal: [f64; 3], cone: f64 },
}

/// One finger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FingerSpec {
    /// A name, e.g. `"thumb"` or `"index"`.
    pub name: String,
    /// The URDF link the fingertip is fixed to.
    pub tip_link: String,
    /// The contact geometry.
    pub tip: Tip,
    /// True for the thumb (at most one finger).
    #[serde(default)]
    pub thumb: bool,
    /// The largest force the fingertip can apply, in N.
    pub max_force: f64,
}

/// The gripper constraints of the planner's second stage (§6.6.1), in m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Constraints {
    /// Smallest distance between two contacts.
    pub min_contact_distance: f64,
    /// Largest distance between two contacts.
    pub max_contact_distance: f64,
}

/// The parsed sidecar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// The hand's name.
    pub name: String,
    /// The URDF, relative to the sidecar's folder.
    pub urdf: String,
    /// The fingers.
    pub fingers: Vec<FingerSpec>,
    /// The gripper constraints.
    pub constraints: Constraints,
    /// The fingertips' torsional friction length γ in m: soft fingers, each of which can
    /// twist the object about the contact normal with a moment of at most γ·f_n
    /// ([`grasp::Friction::soft`]), as pads of rubber do. 0 (the default) is the
    /// chapter's point contact; two opposed point contacts, a parallel-jaw gripper's,
    /// are never force closure.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub torsion: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A finger resolved against the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Finger {
    /// Its sidecar entry.
    pub spec: FingerSpec,
    /// The tip link's index.
    pub link: usize,
}

impl Finger {
    /// The contact point in the tip link frame (for a sphere or a rounded tip, its
    /// centre).
    pub fn tip_point(&self) -> Vector3<f64> {
        match self.spec.tip {
            Tip::Pad { point, .. } => Vector3::from(point),
            Tip::Sphere { center, .. } | Tip::Rounded { center, .. } => Vector3::from(center),
        }
    }

    /// How far the contact lies from the tip point along the object's outward normal,
    /// in m: the radius of a sphere or rounded tip, 0 for a pad.
    pub fn tip_offset(&self) -> f64 {
        match self.spec.tip {
            Tip::Pad { .. } => 0.0,
            Tip::Sphere { radius, .. } | Tip::Rounded { radius, .. } => radius,
        }
    }

    /// The unit direction that must face into the surface, in the tip link frame: a
    /// pad's normal, a rounded tip's cone axis; `None` for a sphere.
    pub fn direction(&self) -> Option<Vector3<f64>> {
        match self.spec.tip {
            Tip::Pad { normal, .. } | Tip::Rounded { normal, .. } => Some(Vector3::from(normal).normalize()),
            Tip::Sphere { .. } => None,
        }
    }

    /// The largest angle between [`Self::direction`] and the inward surface normal, in
    /// rad: a rounded tip's cone, `pad` (the caller's tolerance) for a pad, π for a
    /// sphere.
    pub fn cone(&self, pad: f64) -> f64 {
        match self.spec.tip {
            Tip::Pad { .. } => pad,
            Tip::Rounded { cone, .. } => cone,
            Tip::Sphere { .. } => std::f64::consts::PI,
        }
    }

    /// How far this fingertip is from making `contact` (object frame) with the hand's
    /// links at `poses` and its palm at `object_from_palm`: the distance of the tip point
    /// from where it must be (m) and the angle of [`Self::direction`] from the inward
    /// normal (rad; 0 for a sphere).
    pub fn miss(
        &self,
        poses: &[Isometry3<f64>],
        object_from_palm: &Isometry3<f64>,
        contact: &grasp::Contact,
    ) -> (f64, f64) {
        let n = contact.normal().into_inner();
        let at = object_from_palm * self.tip_in_root(poses);
        let distance = (at - (contact.point() + n * self.tip_offset())).norm();
        let angle = self.direction().map_or(0.0, |d| {
            let facing = object_from_palm.rotation * (poses[self.link].rotation * d);
            facing.dot(&-n).clamp(-1.0, 1.0).acos()
        });
        (distance, angle)
    }

    /// The tip point in the root frame for link poses `poses`.
    pub fn tip_in_root(&self, poses: &[Isometry3<f64>]) -> Point3<f64> {
        poses[self.link] * Point3::from(self.tip_point())
    }
}

/// A hand: its URDF model, fingers and constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Hand {
    /// The kinematic model.
    pub model: HandModel,
    /// The fingers, in sidecar order.
    pub fingers: Vec<Finger>,
    /// The gripper constraints.
    pub constraints: Constraints,
    /// The fingertips' torsional friction length γ in m ([`Sidecar::torsion`]).
    pub torsion: f64,
    /// The sidecar's name for the hand.
    pub name: String,
    /// The folder the hand was loaded from.
    pub folder: PathBuf,
}

fn check_positive(what: String, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::Sidecar { message: format!("{what} must be positive, got {value}") })
    }
}

/// A positive length within [`crate::MAX_LENGTH`], in m.
fn check_length(what: String, value: f64) -> Result<(), Error> {
    check_positive(what.clone(), value)?;
    crate::model::length(what, &[value])
}

impl Hand {
    /// The largest distance between two fingertips over `samples` random configurations
    /// drawn from `rng`, in m: an estimate of how large an object the hand can hold in a
    /// precision grasp.
    pub fn span(&self, rng: &mut impl rand::Rng, samples: usize) -> f64 {
        let mut span = 0.0f64;
        for _ in 0..samples {
            let q = self.model.random_configuration(rng);
            if let Ok(poses) = self.model.forward(&q) {
                let tips: Vec<Point3<f64>> = self.fingers.iter().map(|f| f.tip_in_root(&poses)).collect();
                for (i, a) in tips.iter().enumerate() {
                    for b in &tips[i + 1..] {
                        span = span.max((a - b).norm());
                    }
                }
            }
        }
        span
    }

    /// The contacts the pads make at joint values `q` with the palm at `object_from_palm`:
    /// each pad's point, and its normal reversed as the surface's outward normal (for a
    /// rounded tip, the point of its sphere on the cone axis). This is what IK must
    /// reproduce; a spherical tip has no such contact and is an error.
    pub fn pad_contacts(&self, q: &[f64], object_from_palm: &Isometry3<f64>) -> Result<Vec<grasp::Contact>, Error> {
        let poses = self.model.forward(q)?;
        self.fingers
            .iter()
            .map(|f| {
                let Some(direction) = f.direction() else {
                    return Err(Error::Sidecar {
                        message: format!("finger {} has a spherical tip, not a pad", f.spec.name),
                    });
                };
                let d = object_from_palm.rotation * (poses[f.link].rotation * direction);
                let p = object_from_palm * f.tip_in_root(&poses) + d * f.tip_offset();
                grasp::Contact::new(p.coords.into(), (-d).into()).map_err(|e| Error::Sidecar { message: e.to_string() })
            })
            .collect()
    }

    /// Loads `hand.toml` from a hand folder (or a path to the sidecar itself) and its
    /// URDF.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let sidecar_path = if path.is_dir() { path.join("hand.toml") } else { path.to_path_buf() };
        let folder = sidecar_path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let text = std::fs::read_to_string(&sidecar_path)
            .map_err(|source| Error::Io { path: sidecar_path.display().to_string(), source })?;
        let sidecar: Sidecar = toml::from_str(&text)
            .map_err(|e| Error::Sidecar { message: format!("{}: {e}", sidecar_path.display()) })?;
        let model = HandModel::from_urdf_file(folder.join(&sidecar.urdf))?;
        Self::new(model, sidecar, folder)
    }

    /// A hand from a model and a sidecar; checks that every tip link exists and the
    /// numbers make sense.
    pub fn new(model: HandModel, sidecar: Sidecar, folder: PathBuf) -> Result<Self, Error> {
        if sidecar.fingers.is_empty() {
            return Err(Error::Sidecar { message: "a hand needs at least one finger".into() });
        }
        if sidecar.fingers.iter().filter(|f| f.thumb).count() > 1 {
            return Err(Error::Sidecar { message: "more than one finger is marked as the thumb".into() });
        }
        let c = sidecar.constraints;
        check_positive("max_contact_distance".into(), c.max_contact_distance)?;
        if !(sidecar.torsion.is_finite() && sidecar.torsion >= 0.0) {
            return Err(Error::Sidecar {
                message: format!("torsion must be finite and at least 0 m, got {}", sidecar.torsion),
            });
        }
        crate::model::length("torsion".into(), &[sidecar.torsion])?;
        if !(c.min_contact_distance >= 0.0 && c.min_contact_distance <= c.max_contact_distance) {
            return Err(Error::Sidecar {
                message: format!(
                    "min_contact_distance {} must lie in [0, max_contact_distance]",
                    c.min_contact_distance
                ),
            });
        }
        let mut fingers = Vec::new();
        for f in sidecar.fingers {
            let link = model
                .link_index(&f.tip_link)
                .map_err(|_| Error::UnknownLink { joint: format!("finger {}", f.name), link: f.tip_link.clone() })?;
            check_positive(format!("finger {} max_force", f.name), f.max_force)?;
            match f.tip {
                Tip::Pad { point, normal, radius } => {
                    check_length(format!("finger {} pad radius", f.name), radius)?;
                    if !point.iter().all(|x| x.is_finite())
                        || Vector3::from(normal).norm() < 1e-9
                        || !normal.iter().all(|x| x.is_finite())
                    {
                        return Err(Error::Sidecar {
                            message: format!(
                                "finger {}: pad point {point:?} and normal {normal:?} must be finite, the normal non-zero",
                                f.name
                            ),
                        });
                    }
                    crate::model::length(format!("finger {} pad point", f.name), &point)?;
                }
                Tip::Sphere { center, radius } => {
                    check_length(format!("finger {} tip radius", f.name), radius)?;
                    if !center.iter().all(|x| x.is_finite()) {
                        return Err(Error::Sidecar {
                            message: format!("finger {}: tip centre {center:?} must be finite", f.name),
                        });
                    }
                    crate::model::length(format!("finger {} tip centre", f.name), &center)?;
                }
                Tip::Rounded { center, radius, normal, cone } => {
                    check_length(format!("finger {} tip radius", f.name), radius)?;
                    if !center.iter().chain(&normal).all(|x| x.is_finite()) || Vector3::from(normal).norm() < 1e-9 {
                        return Err(Error::Sidecar {
                            message: format!(
                                "finger {}: tip centre {center:?} and normal {normal:?} must be finite, the normal non-zero",
                                f.name
                            ),
                        });
                    }
                    crate::model::length(format!("finger {} tip centre", f.name), &center)?;
                    if !(cone > 0.0 && cone <= std::f64::consts::FRAC_PI_2) {
                        return Err(Error::Sidecar {
                            message: format!("finger {}: tip cone {cone} rad must lie in (0, π/2]", f.name),
                        });
                    }
                }
            }
            fingers.push(Finger { spec: f, link });
        }
        Ok(Self {
            model,
            fingers,
            constraints: sidecar.constraints,
            torsion: sidecar.torsion,
            name: sidecar.name,
            folder,
        })
    }
}
