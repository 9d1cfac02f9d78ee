//! Hand models for grasp planning (chapter §6.6.1, step 4): any URDF plus a small
//! sidecar (`hand.toml`) naming the fingertips, their contact geometry, the thumb, the
//! fingertip force and the gripper constraints. The URDF is validated on load; forward
//! kinematics and Jacobians cover every link, with mimic couplings applied.
//!
//! ```
//! use hand_kinematics::HandModel;
//! let urdf = r#"<robot name="pincer">
//!   <link name="palm"/><link name="finger"/>
//!   <joint name="slide" type="prismatic">
//!     <parent link="palm"/><child link="finger"/>
//!     <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/>
//!   </joint></robot>"#;
//! let hand = HandModel::from_urdf_str(urdf, std::path::Path::new("."))?;
//! let poses = hand.forward(&[0.03])?;
//! assert!((poses[1].translation.x - 0.03).abs() < 1e-15);
//! # Ok::<(), hand_kinematics::Error>(())
//! ```

mod ik;
mod model;
mod sidecar;

pub use ik::{IkConfig, IkSolver, NEAR_SPREAD, NORMAL_MARGIN, SLIDE_WEIGHT, SPAN_SAMPLES};
pub use model::{Geometry, HandModel, Joint, JointKind, Link, MAX_LENGTH, Mimic, Shape, resolve_mesh_path};
pub use sidecar::{Constraints, Finger, FingerSpec, Hand, Sidecar, Tip};

/// The errors of hand loading and kinematics, each naming what is wrong.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The URDF could not be parsed.
    #[error("URDF: {0}")]
    Urdf(#[from] urdf_rs::UrdfError),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// Two links share a name.
    #[error("two links are called {name:?}")]
    DuplicateLink { name: String },
    /// Two joints share a name.
    #[error("two joints are called {name:?}")]
    DuplicateJoint { name: String },
    /// A joint names a link that does not exist.
    #[error("{joint}: no link called {link:?}")]
    UnknownLink { joint: String, link: String },
    /// A joint that does not exist is named.
    #[error("unknown joint {name:?} ({context})")]
    UnknownJoint { name: String, context: String },
    /// A joint type hands do not use.
    #[error("joint {name:?} has unsupported type {kind:?} (use revolute, continuous, prismatic or fixed)")]
    UnsupportedJoint { name: String, kind: String },
    /// A movable joint with a zero axis.
    #[error("joint {joint:?} has a zero axis")]
    ZeroAxis { joint: String },
    /// Limits that are not finite or not ordered.
    #[error("joint {joint:?} has limits [{lower}, {upper}]")]
    BadLimits { joint: String, lower: f64, upper: f64 },
    /// A link is the child of two joints.
    #[error("link {link:?} is the child of more than one joint")]
    MultipleParents { link: String },
    /// No link without a parent.
    #[error("the URDF has no root link")]
    NoRoot,
    /// More than one link without a parent.
    #[error("the URDF has several root links: {roots:?}")]
    MultipleRoots { roots: Vec<String> },
    /// A link that cannot be reached from the root.
    #[error("link {link:?} lies on a cycle")]
    Cycle { link: String },
    /// Mimic joints that follow each other in a loop.
    #[error("the mimic chain of joint {joint:?} loops")]
    MimicCycle { joint: String },
    /// A geometry with a non-positive size.
    #[error("link {link:?}: {what} must be positive, got {value}")]
    BadGeometry { link: String, what: String, value: f64 },
    /// A NaN or infinite number.
    #[error("{what} is not finite: {value}")]
    NonFinite { what: String, value: f64 },
    /// A length beyond [`MAX_LENGTH`].
    #[error("{what} is {value} m; a hand's lengths must lie within ±{max} m (is the unit mm?)", max = MAX_LENGTH)]
    TooLong { what: String, value: f64 },
    /// A joint vector of the wrong length.
    #[error("the hand has {expected} independent joints, got {got} values")]
    JointCount { expected: usize, got: usize },
    /// Link poses of the wrong length, or a link index out of range.
    #[error("the hand has {links} links, got {poses} poses and link index {link}")]
    PoseCount { links: usize, poses: usize, link: usize },
    /// A bad sidecar.
    #[error("hand sidecar: {message}")]
    Sidecar { message: String },
}

#[cfg(test)]
mod tests;
