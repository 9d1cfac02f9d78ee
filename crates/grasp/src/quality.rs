//! The result of a grasp quality evaluation and the trait that computes it (§6.2.4, §6.3).

use crate::{Grasp, Wrench};

/// Certified bounds on a quality value: the true value lies in `[lower, upper]`.
///
/// For the sphere task wrench space the value is the radius, in N, of the largest
/// ball about the origin inside the grasp wrench space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// A value the true quality is at least.
    pub lower: f64,
    /// A value the true quality is at most.
    pub upper: f64,
}

impl Bounds {
    /// The midpoint of the interval.
    pub fn mid(&self) -> f64 {
        0.5 * (self.lower + self.upper)
    }

    /// The width of the interval, `upper − lower`.
    pub fn gap(&self) -> f64 {
        self.upper - self.lower
    }
}

/// Evidence that a grasp is not force closure: a unit direction `u` in wrench space
/// along which no wrench of the grasp reaches further than `support`.
///
/// Every wrench `w` the grasp can apply has `u·w ≤ support`, and the support value
/// computed on the set the measure ran on was at most the evaluator's zero tolerance, so
/// the grasp cannot resist a disturbance `−u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Witness {
    /// The unit direction in wrench space.
    pub direction: Wrench,
    /// A certified upper bound on the support value `max u·w` over the grasp wrench
    /// space, in N: the computed value plus its rounding allowance (about 10⁻¹³ of the
    /// set's largest coordinate), so it may exceed the zero tolerance by that much.
    pub support: f64,
}

/// What a quality evaluation found.
///
/// Force closure is decided only with certainty: `lower > 0` proves it and a
/// [`Witness`] disproves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quality {
    /// The grasp is force closure, with certified bounds on its quality.
    ForceClosure(Bounds),
    /// The grasp is not force closure.
    NotForceClosure(Witness),
    /// The iteration budget ran out before force closure was decided; the bounds hold.
    Undecided(Bounds),
}

impl Quality {
    /// Bounds on the quality; a grasp that is not force closure has quality 0 to within
    /// its witness' support value.
    pub fn bounds(&self) -> Bounds {
        match *self {
            Quality::ForceClosure(b) | Quality::Undecided(b) => b,
            Quality::NotForceClosure(w) => Bounds { lower: 0.0, upper: w.support.max(0.0) },
        }
    }

    /// True when force closure was proved.
    pub fn is_force_closure(&self) -> bool {
        matches!(self, Quality::ForceClosure(_))
    }
}

/// A quality value with the work it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityReport {
    /// The verdict and its bounds.
    pub quality: Quality,
    /// Refinement steps taken after the initial hull (for a force-closure decision
    /// without a hull, the support queries of that decision).
    pub iterations: usize,
    /// Vertices of the final inner hull (or of the decision's simplex).
    pub n_vertices: usize,
    /// Facets of the final inner hull (or of the decision's simplex).
    pub n_facets: usize,
}

/// Planner stage 4 of §6.6.1: the quality of a set of contacts.
pub trait QualityEvaluator {
    /// Evaluates one grasp.
    fn quality(&self, grasp: &Grasp) -> QualityReport;
}

impl<T: QualityEvaluator + ?Sized> QualityEvaluator for &T {
    fn quality(&self, grasp: &Grasp) -> QualityReport {
        (**self).quality(grasp)
    }
}

impl<T: QualityEvaluator + ?Sized> QualityEvaluator for Box<T> {
    fn quality(&self, grasp: &Grasp) -> QualityReport {
        (**self).quality(grasp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bounds' midpoint and width, and what each verdict gives: a witness is quality
    /// 0 to within its support (never a negative upper bound); only a proof is force
    /// closure.
    #[test]
    fn bounds_and_verdicts() {
        let b = Bounds { lower: 0.25, upper: 0.75 };
        assert_eq!((b.mid(), b.gap()), (0.5, 0.5));
        let b = Bounds { lower: 1.0, upper: 4.0 };
        assert_eq!((b.mid(), b.gap()), (2.5, 3.0));
        assert!(Quality::ForceClosure(b).is_force_closure());
        assert!(!Quality::Undecided(b).is_force_closure());
        assert_eq!(Quality::Undecided(b).bounds(), b);
        let w = Witness { direction: Wrench::x(), support: 1e-13 };
        assert!(!Quality::NotForceClosure(w).is_force_closure());
        assert_eq!(Quality::NotForceClosure(w).bounds(), Bounds { lower: 0.0, upper: 1e-13 });
        let w = Witness { direction: Wrench::x(), support: -0.5 };
        assert_eq!(Quality::NotForceClosure(w).bounds(), Bounds { lower: 0.0, upper: 0.0 });
    }
}
