//! Planner stage 7 of §6.6.1: does a configured hand intrude into the object?

use crate::{Grasp, HandConfiguration};

/// How a link collides.
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionKind {
    /// The link penetrates the object's surface.
    Penetration,
    /// The link lies wholly inside the object.
    Inside,
    /// The link overlaps another link of the hand (not its neighbour in the tree).
    SelfCollision {
        /// The other link's name.
        other: String,
    },
    /// The link reaches below the table the object stands on (a horizontal plane).
    BelowTable,
    /// The configuration could not be posed (e.g. a joint vector of the wrong length).
    InvalidConfiguration {
        /// What was wrong.
        detail: String,
    },
}

/// Why a configuration fails the collision stage: a value the planner counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// The offending link's name.
    pub link: String,
    /// How deep it is, in m (for [`CollisionKind::Inside`], the depth of the link's
    /// centre below the surface plus its inner radius).
    pub depth: f64,
    /// How it collides.
    pub kind: CollisionKind,
}

impl std::fmt::Display for Collision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mm = self.depth * 1e3;
        match &self.kind {
            CollisionKind::Penetration => write!(f, "link {} penetrates the object by {mm:.2} mm", self.link),
            CollisionKind::Inside => write!(f, "link {} is inside the object ({mm:.2} mm deep)", self.link),
            CollisionKind::SelfCollision { other } => {
                write!(f, "link {} overlaps link {other} by {mm:.2} mm", self.link)
            }
            CollisionKind::BelowTable => write!(f, "link {} reaches {mm:.2} mm below the table", self.link),
            CollisionKind::InvalidConfiguration { detail } => write!(f, "link {}: {detail}", self.link),
        }
    }
}

/// Checks a configured hand against the object.
pub trait CollisionChecker {
    /// `Ok(())` when no link intrudes into the object beyond the checker's tolerance
    /// (the fingertips may touch at their assigned contacts of `grasp`).
    fn check(&self, grasp: &Grasp, configuration: &HandConfiguration) -> Result<(), Collision>;
}

impl<T: CollisionChecker + ?Sized> CollisionChecker for &T {
    fn check(&self, grasp: &Grasp, configuration: &HandConfiguration) -> Result<(), Collision> {
        (**self).check(grasp, configuration)
    }
}

/// A checker that accepts everything, for users who skip the collision stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoCollisionCheck;

impl CollisionChecker for NoCollisionCheck {
    fn check(&self, _grasp: &Grasp, _configuration: &HandConfiguration) -> Result<(), Collision> {
        Ok(())
    }
}
