//! Planner stage 6 of §6.6.1: a hand configuration that reaches a set of contacts.

use crate::Grasp;
use nalgebra::Isometry3;

/// A hand pose and joint vector whose fingertips touch a grasp's contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct HandConfiguration {
    /// The hand's root (palm) frame in the object frame.
    pub object_from_palm: Isometry3<f64>,
    /// The independent joint values, in rad or m, in the hand model's order.
    pub joints: Vec<f64>,
    /// For each contact, the index of the finger that makes it.
    pub assignment: Vec<usize>,
    /// The largest fingertip distance from its contact, in m.
    pub position_residual: f64,
    /// The largest angle between a pad's normal and the inward surface normal, in rad.
    pub normal_residual: f64,
}

/// Why a hand cannot make a grasp: a value the planner counts, not an error.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// More contacts than fingers, or fewer than the hand needs.
    FingerCount { contacts: usize, fingers: usize },
    /// The contacts violate the gripper constraints (min/max contact distance).
    Constraint { detail: String },
    /// The solver did not reach the contacts within its iteration bound.
    Unreachable { position_residual: f64, detail: String },
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rejection::FingerCount { contacts, fingers } => write!(f, "{contacts} contacts for {fingers} fingers"),
            Rejection::Constraint { detail } => write!(f, "gripper constraint: {detail}"),
            Rejection::Unreachable { position_residual, detail } => {
                write!(f, "no IK solution ({detail}; closest fingertip miss {:.1} mm)", position_residual * 1e3)
            }
        }
    }
}

/// Configures a hand for a grasp (fingertip IK).
pub trait HandConfigurator {
    /// A configuration whose fingertips touch `grasp`'s contacts, or why there is none.
    fn configure(&self, grasp: &Grasp) -> Result<HandConfiguration, Rejection>;

    /// The same, starting near `hint` (e.g. the pose a contact generator found). The
    /// default ignores the hint.
    fn configure_near(&self, grasp: &Grasp, hint: &HandConfiguration) -> Result<HandConfiguration, Rejection> {
        let _ = hint;
        self.configure(grasp)
    }
}

impl<T: HandConfigurator + ?Sized> HandConfigurator for &T {
    fn configure(&self, grasp: &Grasp) -> Result<HandConfiguration, Rejection> {
        (**self).configure(grasp)
    }

    fn configure_near(&self, grasp: &Grasp, hint: &HandConfiguration) -> Result<HandConfiguration, Rejection> {
        (**self).configure_near(grasp, hint)
    }
}
