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
    /// How deep it is, in m (for [`CollisionKind::Inside`], a lower bound: the depth of
    /// the link's centre below the surface plus its inner radius, or of the shallowest
    /// point of a capsule's axis when that is within the radius and the tolerance of the
    /// surface).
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Depths are written in mm, with each kind's wording.
    #[test]
    fn collisions_say_how_deep_in_mm() {
        let c = |kind| Collision { link: "index_tip".into(), depth: 0.00125, kind };
        assert_eq!(c(CollisionKind::Penetration).to_string(), "link index_tip penetrates the object by 1.25 mm");
        assert_eq!(c(CollisionKind::Inside).to_string(), "link index_tip is inside the object (1.25 mm deep)");
        let other = CollisionKind::SelfCollision { other: "thumb_tip".into() };
        assert_eq!(c(other).to_string(), "link index_tip overlaps link thumb_tip by 1.25 mm");
        assert_eq!(c(CollisionKind::BelowTable).to_string(), "link index_tip reaches 1.25 mm below the table");
        let bad = CollisionKind::InvalidConfiguration { detail: "3 joints, expected 4".into() };
        assert_eq!(c(bad).to_string(), "link index_tip: 3 joints, expected 4");
    }
}
