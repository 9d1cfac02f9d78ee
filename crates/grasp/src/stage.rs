//! Planner stages 1, 2, 3 and 5 of §6.6.1: drawing candidate contacts and the cheap
//! tests on the contacts alone (gripper constraints, heuristic force closure, edges).

use crate::{Grasp, HandConfiguration};

/// A drawn candidate: its contacts and, when the generator posed the hand to find them,
/// that configuration as a starting point for IK.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The contacts.
    pub grasp: Grasp,
    /// A hand configuration near one that makes the contacts.
    pub hint: Option<HandConfiguration>,
}

/// Draws candidate contacts (planner stage 1).
///
/// A generator is a pure function of the seed, so that a planner can hand candidate
/// `i` the seed `f(seed, i)` and get the same candidates whatever the thread count.
pub trait ContactGenerator {
    /// The candidate with this seed, or why none could be drawn.
    fn generate(&self, seed: u64) -> Result<Candidate, String>;
}

impl<T: ContactGenerator + ?Sized> ContactGenerator for &T {
    fn generate(&self, seed: u64) -> Result<Candidate, String> {
        (**self).generate(seed)
    }
}

/// A test of a grasp's contacts alone (planner stages 2, 3 and 5).
pub trait GraspFilter {
    /// `Ok(())` when the grasp passes; otherwise a sentence that names the values.
    fn test(&self, grasp: &Grasp) -> Result<(), String>;
}

impl<T: GraspFilter + ?Sized> GraspFilter for &T {
    fn test(&self, grasp: &Grasp) -> Result<(), String> {
        (**self).test(grasp)
    }
}

/// A filter that passes everything, for users who skip a stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PassAll;

impl GraspFilter for PassAll {
    fn test(&self, _grasp: &Grasp) -> Result<(), String> {
        Ok(())
    }
}
