//! The plan file: `grasp quality`'s contact form, plus each grasp's quality bounds,
//! palm pose, joint values and finger assignment, and the stage counters.

use crate::{Error, Plan, Setup, StageStats};
use grasp::{Contact, Grasp};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// One contact as written in files: a point in m and the outward surface normal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSpec {
    /// The contact point in the object frame, in m.
    pub point: [f64; 3],
    /// The outward unit surface normal (any positive length is normalised).
    pub normal: [f64; 3],
    /// The finger that makes the contact, where a planner assigned one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finger: Option<String>,
}

impl ContactSpec {
    /// The validated contact.
    pub fn contact(&self) -> Result<Contact, grasp::Error> {
        Contact::new(self.point, self.normal)
    }
}

/// Certified bounds of Q and the task space they are for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QualitySpec {
    /// Lower bound (N for the sphere; Q_BF's scale factor for the OWS).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// `"ows"` or `"sphere"`, as `grasp quality --tws`.
    pub tws: String,
}

/// A rigid pose: the palm frame in the object frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseSpec {
    /// Translation in m.
    pub translation: [f64; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub rotation_xyzw: [f64; 4],
}

impl PoseSpec {
    /// From an isometry.
    pub fn of(iso: &nalgebra::Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let q = iso.rotation.coords;
        Self { translation: [t.x, t.y, t.z], rotation_xyzw: [q[0], q[1], q[2], q[3]] }
    }

    /// Back to an isometry; the quaternion is normalised.
    pub fn isometry(&self) -> Result<nalgebra::Isometry3<f64>, Error> {
        let [x, y, z, w] = self.rotation_xyzw;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        if !(q.norm() > 1e-9 && q.coords.iter().chain(&self.translation).all(|v| v.is_finite())) {
            return Err(Error::PlanFile { detail: format!("palm pose {self:?} is not a finite pose") });
        }
        Ok(nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(nalgebra::Vector3::from(self.translation)),
            nalgebra::UnitQuaternion::from_quaternion(q),
        ))
    }
}

/// IK residuals of a grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IkSpec {
    /// Largest fingertip distance from its contact, in m.
    pub position_residual: f64,
    /// Largest pad-normal angle from the inward surface normal, in rad.
    pub normal_residual: f64,
}

/// One planned grasp in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspOut {
    /// The contacts with their fingers.
    pub contacts: Vec<ContactSpec>,
    /// Certified quality bounds.
    pub quality: QualitySpec,
    /// The palm pose in the object frame.
    pub palm_pose: PoseSpec,
    /// The independent joint values by joint name, in rad or m.
    pub joints: BTreeMap<String, f64>,
    /// The candidate's index in the seeded sequence.
    pub candidate: u64,
    /// IK residuals.
    pub ik: IkSpec,
}

/// A rejected candidate in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RejectedOut {
    /// The candidate's index.
    pub candidate: u64,
    /// The stage that rejected it.
    pub stage: String,
    /// Why.
    pub reason: String,
    /// Its contacts, when it had any.
    #[serde(default)]
    pub contacts: Vec<ContactSpec>,
}

/// The plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    /// The hand folder.
    pub hand: String,
    /// The object file.
    pub object: String,
    /// Friction coefficient (read by `grasp quality` as the file's μ).
    pub mu: f64,
    /// Soft fingers' torsional friction length γ in m (read by `grasp quality` as the
    /// file's `torsion`); absent for point contacts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsion: Option<f64>,
    /// The seed.
    pub seed: u64,
    /// The quality threshold of stage 4.
    pub min_quality: f64,
    /// The height of the table under the object, in m, when there was one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<f64>,
    /// The accepted grasps, best first.
    pub grasps: Vec<GraspOut>,
    /// Per-stage counters.
    pub stages: Vec<StageStats>,
    /// Candidates judged.
    pub candidates: u64,
    /// Setup wall time, in s.
    pub setup_seconds: f64,
    /// Planning wall time, in s.
    pub seconds: f64,
    /// Wall time to the first accepted grasp, in s.
    pub time_to_first_grasp: Option<f64>,
    /// Why planning stopped.
    pub stop: String,
    /// Why nothing was found, when nothing was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<String>,
}

fn contacts_of(grasp: &Grasp, fingers: Option<Vec<String>>) -> Vec<ContactSpec> {
    grasp
        .contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| ContactSpec {
            point: c.point().coords.into(),
            normal: c.normal().into_inner().into(),
            finger: fingers.as_ref().and_then(|f| f.get(i).cloned()),
        })
        .collect()
}

impl PlanFile {
    /// The file of a plan made with a setup.
    pub fn new(setup: &Setup, plan: &Plan, seed: u64) -> Self {
        let model = &setup.hand.model;
        let grasps = plan
            .grasps
            .iter()
            .map(|g| {
                let c = &g.configuration;
                let fingers = c.assignment.iter().map(|&f| setup.hand.fingers[f].spec.name.clone()).collect();
                let joints =
                    model.dofs().iter().zip(&c.joints).map(|(&j, &v)| (model.joints()[j].name.clone(), v)).collect();
                GraspOut {
                    contacts: contacts_of(&g.grasp, Some(fingers)),
                    quality: QualitySpec {
                        lower: g.quality.lower,
                        upper: g.quality.upper,
                        tws: setup.options.tws.name().into(),
                    },
                    palm_pose: PoseSpec::of(&c.object_from_palm),
                    joints,
                    candidate: g.candidate,
                    ik: IkSpec { position_residual: c.position_residual, normal_residual: c.normal_residual },
                }
            })
            .collect();
        Self {
            hand: setup.hand_path.display().to_string(),
            object: setup.object_path.display().to_string(),
            mu: setup.friction.mu(),
            torsion: Some(setup.friction.torsion()).filter(|&t| t > 0.0),
            seed,
            min_quality: setup.min_quality,
            table: setup.options.collision.table,
            grasps,
            stages: plan.stages.clone(),
            candidates: plan.candidates,
            setup_seconds: setup.elapsed.as_secs_f64(),
            seconds: plan.elapsed.as_secs_f64(),
            time_to_first_grasp: plan.time_to_first.map(|d| d.as_secs_f64()),
            stop: plan.stop.name().into(),
            diagnosis: plan.diagnosis(),
        }
    }

    /// The rejected candidates of a plan, for study.
    pub fn rejected(plan: &Plan) -> Vec<RejectedOut> {
        plan.rejected
            .iter()
            .map(|r| RejectedOut {
                candidate: r.candidate,
                stage: r.stage.name().into(),
                reason: r.reason.clone(),
                contacts: r.grasp.as_ref().map(|g| contacts_of(g, None)).unwrap_or_default(),
            })
            .collect()
    }

    /// Reads a plan file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        serde_json::from_str(&text).map_err(|e| Error::PlanFile { detail: format!("{}: {e}", path.display()) })
    }

    /// The joint vector of grasp `i` in the model's order; a joint missing from the file
    /// or unknown to the model is an error.
    pub fn joint_vector(&self, i: usize, model: &hand_kinematics::HandModel) -> Result<Vec<f64>, Error> {
        let g = self.grasps.get(i).ok_or_else(|| Error::PlanFile {
            detail: format!("grasp {i} asked for, the plan has {}", self.grasps.len()),
        })?;
        for name in g.joints.keys() {
            if model.joint_index(name).is_err() {
                return Err(Error::PlanFile { detail: format!("grasp {i}: unknown joint {name:?}") });
            }
        }
        model
            .dofs()
            .iter()
            .map(|&j| {
                let name = &model.joints()[j].name;
                g.joints
                    .get(name)
                    .copied()
                    .ok_or_else(|| Error::PlanFile { detail: format!("grasp {i}: no value for joint {name:?}") })
            })
            .collect()
    }
}

#[derive(Deserialize)]
struct GraspFileGrasp {
    contacts: Vec<ContactSpec>,
}

#[derive(Deserialize)]
struct GraspFile {
    grasps: Vec<GraspFileGrasp>,
}

/// The first grasp of a file in `grasp quality`'s form (e.g. `objects/glass.human.json`).
pub fn read_first_grasp(path: &Path) -> Result<Grasp, Error> {
    let human = |detail: String| Error::Human { path: path.to_path_buf(), detail };
    let text = std::fs::read_to_string(path).map_err(|e| human(e.to_string()))?;
    let file: GraspFile = serde_json::from_str(&text).map_err(|e| human(e.to_string()))?;
    let first = file.grasps.first().ok_or_else(|| human("the file has no grasps".into()))?;
    let contacts = first
        .contacts
        .iter()
        .enumerate()
        .map(|(i, c)| c.contact().map_err(|e| human(format!("contact {i}: {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    Grasp::new(contacts).map_err(|e| human(e.to_string()))
}
