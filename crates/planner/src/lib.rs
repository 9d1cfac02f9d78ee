//! The generate-and-test grasp planner of chapter §6.6 (fig. 6.16).
//!
//! Candidates pass through seven stages in order of cost, each one of the core crate's
//! small traits so that any can be swapped (another hand, another contact generator, no
//! collision check):
//!
//! 1. contact generation ([`grasp::ContactGenerator`]): one contact per finger on the surface;
//! 2. gripper constraints ([`grasp::GraspFilter`]): the sidecar's contact distances;
//! 3. a heuristic force-closure test ([`grasp::GraspFilter`]): necessary, never wrong when
//!    it rejects;
//! 4. the quality Q_BF ([`grasp::QualityEvaluator`]) above a threshold;
//! 5. the edge check ([`grasp::GraspFilter`]): no contact near a sharp edge;
//! 6. fingertip IK ([`grasp::HandConfigurator`]);
//! 7. collision ([`grasp::CollisionChecker`]).
//!
//! [`Setup::load`] builds the default stages for a hand folder and a mesh;
//! [`Planner::plan`] runs them, multi-threaded and deterministic for a seed.
//!
//! ```no_run
//! use planner::{PlanConfig, Setup, SetupOptions};
//! let setup = Setup::load("hands/dlr_hand_ii".as_ref(), "objects/glass.obj".as_ref(), SetupOptions::default())?;
//! let plan = setup.planner()?.plan(&PlanConfig { grasps: 3, ..PlanConfig::default() })?;
//! for g in &plan.grasps {
//!     println!("Q in [{:.3}, {:.3}]", g.quality.lower, g.quality.upper);
//! }
//! # Ok::<(), planner::Error>(())
//! ```

mod output;
mod pipeline;
pub mod render;
mod setup;
pub mod stages;

pub use output::{ContactSpec, GraspOut, IkSpec, PlanFile, PoseSpec, QualitySpec, RejectedOut, read_first_grasp};
pub use pipeline::{
    EXAMPLES, Plan, PlanConfig, PlannedGrasp, Planner, Rejected, STAGE_NAMES, Stage, StageStats, Stages, StopReason,
    candidate_seed,
};
pub use setup::{
    Generator, HumanReference, MinQuality, SCREEN_REL_TOL, Setup, SetupOptions, TOO_LARGE_SPANS, TOO_SMALL_SPANS,
    Table, TaskSpace, load_hand, load_object, size_warning,
};

use std::path::PathBuf;

/// The errors of planning, each naming the bad value or file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file that does not exist.
    #[error("{what} {path} does not exist")]
    Missing { what: &'static str, path: PathBuf },
    /// A hand given without its `hand.toml`.
    #[error(
        "hand {path} has no sidecar (hand.toml): the planner needs the fingertips, their pads and the gripper constraints (see hands/README.md; `grasp hand sidecar` drafts one from the URDF)"
    )]
    NoSidecar { path: PathBuf },
    /// The hand could not be loaded.
    #[error("hand {path}: {source}")]
    Hand { path: PathBuf, source: hand_kinematics::Error },
    /// The object could not be loaded (the mesh's own errors name the file).
    #[error("object: {source}")]
    Object { path: PathBuf, source: object::Error },
    /// The OWS needs a closed solid.
    #[error(
        "object {path} is not a closed solid ({report}); the OWS quality needs its volume for the centre of mass: mend the mesh or plan with --tws sphere"
    )]
    NotClosed { path: PathBuf, report: String },
    /// The object has no area to draw contacts from.
    #[error("object {path} has no surface area to place contacts on")]
    NoArea { path: PathBuf },
    /// A bad option.
    #[error("{what} is {value}; it must be {need}")]
    Option { what: &'static str, value: String, need: &'static str },
    /// The human-like grasp file could not be used.
    #[error("human-like grasp {path}: {detail}")]
    Human { path: PathBuf, detail: String },
    /// A bad plan file.
    #[error("plan file: {detail}")]
    PlanFile { detail: String },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {message}")]
    Threads { message: String },
    /// A core value was refused.
    #[error(transparent)]
    Grasp(#[from] grasp::Error),
    /// The OWS could not be built.
    #[error(transparent)]
    Ows(#[from] ows_ellipsoid::Error),
    /// The collision checker could not be built.
    #[error(transparent)]
    Collision(#[from] collision::Error),
}

#[cfg(test)]
mod tests;
