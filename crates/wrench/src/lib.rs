//! Friction cones, the exact grasp wrench space and the grasp quality measure of
//! chapter §6.2–6.3: the contact wrench map (eqs. 6.13–6.15), the exact cone support
//! with the four cases of fig. 6.8, the incremental weakest-wrench algorithm of §6.3.3,
//! and the Ferrari–Canny baselines on DGWS_Q1 (eq. 6.9) and DGWS_Q2 (eq. 6.10).
//!
//! ```
//! use grasp::{Contact, Friction, Grasp, TorqueReference};
//! use wrench::{Method, SphereEvaluator};
//! use grasp::QualityEvaluator;
//! // Four contacts on a sphere of radius 5 cm, as a tetrahedron.
//! let s = 0.05 / 3f64.sqrt();
//! let contacts = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]
//!     .map(|d| Contact::new([d[0] * s, d[1] * s, d[2] * s], d).unwrap());
//! let grasp = Grasp::new(contacts.to_vec())?;
//! let reference = TorqueReference::new([0.0; 3], 0.05)?;
//! let eval = SphereEvaluator::new(Friction::new(0.5)?, reference, Method::Exact)?;
//! let report = eval.quality(&grasp);
//! assert!(report.quality.is_force_closure());
//! let b = report.quality.bounds();
//! assert!(b.upper - b.lower <= 1e-3 * b.upper);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod closure;
pub mod cone;
pub mod gws;
pub mod quality;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use cone::{ConeSupport, ContactCone, EdgeConvention, ProjectionCase, tangent_basis};
pub use gws::{
    GraspWrenchSpace, LinearizedGws, MAX_EDGES, MAX_INITIAL_ANGLE, MAX_LEVER_RATIO, MAX_MINKOWSKI_POINTS,
    MIN_LEVER_RATIO, Mapped, Support, UnionGws, minkowski_points, union_points,
};
pub use quality::{
    Goal, HYPERPLANE_TOL, POINT_ROUNDING, POLYTOPE_REL_TOL, QualityConfig, Step, TaskQuality, Unresisted, ball_quality,
    ball_quality_traced, full_hull_quality, sphere_quality, task_quality,
};

use grasp::{Bounds, Friction, Grasp, Quality, QualityEvaluator, QualityReport, TorqueReference, Wrench};

/// The errors of wrench computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A linearised cone needs at least three edges and at most [`gws::MAX_EDGES`].
    #[error("a linearised friction cone needs between 3 and {max} edges, got {edges}", max = gws::MAX_EDGES)]
    EdgeCount { edges: usize },
    /// The full Minkowski point set would be too large.
    #[error("DGWS_Q2 with {edges} edges and {contacts} contacts has more than {limit} points")]
    TooManyPoints { edges: usize, contacts: usize, limit: usize },
    /// A point set to measure (the full-hull baselines) needs at least one point.
    #[error("the wrench point set has no points")]
    NoPoints,
    /// A task TWS needs at least one wrench.
    #[error("the task wrench space has no wrenches")]
    EmptyTask,
    /// A task wrench had a NaN or infinite component.
    #[error("task wrench {index} has a non-finite component: {value}")]
    NonFiniteTask { index: usize, value: f64 },
    /// A zero task wrench can be scaled without bound.
    #[error("task wrench {index} is zero")]
    ZeroTask { index: usize },
    /// The centre of a ball TWS must be finite.
    #[error("the task ball's centre has a non-finite component: {value}")]
    NonFiniteCenter { value: f64 },
    /// The centre of a ball TWS must lie inside the unit ball, so that the TWS holds the
    /// origin.
    #[error("the task ball's centre is at distance {norm} from the origin; it must be below 1")]
    CenterOutside { norm: f64 },
    /// No facet of the inner hull faces a task wrench's ray: the hull is broken.
    #[error("no hull facet bounds the ray of task wrench {task}")]
    NoRayExit { task: usize },
    /// The contacts are too far from (or too near to) the reference point for the torque
    /// length λ: torques/λ and forces differ too much in scale to be resolved together.
    #[error(
        "contact {contact} is {ratio:.3e} torque lengths from the reference point; the largest lever arm over \
         λ must lie in [{min:e}, {max:e}] (or be 0) for forces and torques/λ to be resolved together: \
         choose λ near the grasp's size",
        min = gws::MIN_LEVER_RATIO,
        max = gws::MAX_LEVER_RATIO
    )]
    LeverRatio { contact: usize, ratio: f64 },
    /// A soft finger's torsional friction length is out of scale with the torque length.
    #[error(
        "contact {contact}'s torsional friction is {ratio:.3e} torque lengths; γ/λ must not exceed {max:e} for \
         forces and torques/λ to be resolved together: choose λ near the grasp's size",
        max = gws::MAX_LEVER_RATIO
    )]
    TorsionRatio { contact: usize, ratio: f64 },
    /// The wrench space is thinner than the hull's tolerance in some direction, yet its
    /// support does not show it flat there: neither verdict can be proved at this scale.
    #[error(
        "the wrench space is thinner than the hull's tolerance in {missing} direction(s) but not flat to zero \
         support ({source}); forces and torques/λ may differ too much in scale, or the contacts be nearly collinear"
    )]
    Thin { missing: usize, source: hull::HullError },
    /// The hull failed.
    #[error("convex hull: {0}")]
    Hull(#[from] hull::HullError),
}

/// Which GWS model a [`SphereEvaluator`] measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The exact GWS of eq. (6.3) by the incremental algorithm of §6.3.3.
    Exact,
    /// Ferrari–Canny ε on DGWS_Q1 (eq. 6.9), by a full hull of `edges · k` points.
    L1 { edges: usize, convention: EdgeConvention },
    /// Ferrari–Canny ε on DGWS_Q2 (eq. 6.10), computed without enumerating the
    /// `(edges + 1)^k` Minkowski points: the incremental algorithm on the linearised
    /// support, iterated to the polytope's own vertices.
    Linf { edges: usize, convention: EdgeConvention },
}

/// Number of starting edges per contact in the exact algorithm (§6.3.3, step 1).
pub const INITIAL_EDGES: usize = 4;

/// Sphere-TWS quality of grasps for one friction coefficient and reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereEvaluator {
    friction: Friction,
    reference: TorqueReference,
    method: Method,
    config: QualityConfig,
}

impl SphereEvaluator {
    /// An evaluator with the default tolerances; a linearised method needs `edges ≥ 3`.
    pub fn new(friction: Friction, reference: TorqueReference, method: Method) -> Result<Self, Error> {
        if let Method::L1 { edges, .. } | Method::Linf { edges, .. } = method {
            gws::check_edges(edges)?;
        }
        Ok(Self { friction, reference, method, config: QualityConfig::default() })
    }

    /// The same evaluator with other tolerances.
    pub fn with_config(self, config: QualityConfig) -> Self {
        Self { config, ..self }
    }

    /// The tolerances in use.
    pub fn config(&self) -> &QualityConfig {
        &self.config
    }

    /// Evaluates one grasp; an error means the hull numerics failed.
    pub fn try_quality(&self, grasp: &Grasp) -> Result<QualityReport, Error> {
        let gws = GraspWrenchSpace::checked(grasp, self.friction, &self.reference)?;
        match self.method {
            Method::Exact => {
                let initial = gws.initial_wrenches();
                sphere_quality(&gws, initial, &self.config)
            }
            Method::L1 { edges, convention } => in_unit_norm(convention, self.friction, &self.config, |config| {
                full_hull_quality(&union_points(&gws, edges, EdgeConvention::UnitNorm)?, config)
            }),
            Method::Linf { edges, convention } => in_unit_norm(convention, self.friction, &self.config, |config| {
                let lin = LinearizedGws::new(&gws, edges, EdgeConvention::UnitNorm)?;
                let initial = gws.edge_wrenches(edges, EdgeConvention::UnitNorm);
                // A polytope has finitely many vertices: refine to the hull tolerance.
                let config = QualityConfig { rel_tol: POLYTOPE_REL_TOL, abs_tol: 1e-12, ..*config };
                sphere_quality(&lin, initial, &config)
            }),
        }
    }
}

/// The task measure (§6.3.3 for a TWS of task wrenches `tasks`, torques already over
/// λ) on the GWS model `method`: the exact GWS, or DGWS_Q1 or DGWS_Q2 refined to the
/// polytope's own vertices, as [`SphereEvaluator::try_quality`] measures the sphere
/// (unit-normal edges at unit norm, as there).
pub fn task_quality_of(
    gws: &GraspWrenchSpace,
    method: Method,
    tasks: &[Wrench],
    config: &QualityConfig,
) -> Result<TaskQuality, Error> {
    let (edges, convention, linf) = match method {
        Method::Exact => return task_quality(gws, gws.initial_wrenches(), tasks, config),
        Method::L1 { edges, convention } => (edges, convention, false),
        Method::Linf { edges, convention } => (edges, convention, true),
    };
    gws::check_edges(edges)?;
    let unit = EdgeConvention::UnitNorm;
    // One μ for every contact (`GraspWrenchSpace::new`); a grasp has a contact.
    let s = gws.cones().first().map_or(1.0, |k| unit_normal_scale(convention, k.mu()));
    // A polytope has finitely many vertices: refine to the hull's own tolerance.
    let config = QualityConfig { rel_tol: POLYTOPE_REL_TOL, abs_tol: 1e-12, ..config.in_units_of(s) };
    let initial = gws.edge_wrenches(edges, unit);
    let measure = if linf {
        task_quality(&LinearizedGws::new(gws, edges, unit)?, initial, tasks, &config)?
    } else {
        task_quality(&UnionGws::new(gws, edges, unit)?, initial, tasks, &config)?
    };
    Ok(if s == 1.0 { measure } else { measure.times(s) })
}

/// How many times larger the linearised sets of `convention` are than the unit-norm
/// ones: `√(1 + μ²)` for unit-normal edges (from `hypot`, finite for every finite μ),
/// 1 for unit-norm ones.
fn unit_normal_scale(convention: EdgeConvention, mu: f64) -> f64 {
    match convention {
        EdgeConvention::UnitNorm => 1.0,
        EdgeConvention::UnitNormal => mu.hypot(1.0),
    }
}

/// A linearised measure in the edge `convention`, computed on unit-norm edges.
///
/// Unit-normal edges are unit-norm ones times `s = √(1 + μ²)`, so DGWS_Q1 and DGWS_Q2
/// are `s` times theirs and so is ε; the witness directions are the same. Computing at
/// unit norm keeps the hull's coordinates near 1 for any μ (unit-normal edges reach
/// 10¹⁵⁴ and more, where the hull's products overflow), and the measure in N is the
/// same: the tolerances in N (`abs_tol`, `zero_support`, the goal's values) are divided
/// by `s` on the way in and the bounds multiplied by it on the way out, rounded outward.
fn in_unit_norm(
    convention: EdgeConvention,
    friction: Friction,
    config: &QualityConfig,
    measure: impl FnOnce(&QualityConfig) -> Result<QualityReport, Error>,
) -> Result<QualityReport, Error> {
    match unit_normal_scale(convention, friction.mu()) {
        1.0 => measure(config),
        s => Ok(quality::times(measure(&config.in_units_of(s))?, s)),
    }
}

impl QualityEvaluator for SphereEvaluator {
    /// Evaluates one grasp; a failure of the numerics gives `Undecided` with the trivial
    /// bounds `[0, ∞)`.
    fn quality(&self, grasp: &Grasp) -> QualityReport {
        self.try_quality(grasp).unwrap_or(QualityReport {
            quality: Quality::Undecided(Bounds { lower: 0.0, upper: f64::INFINITY }),
            iterations: 0,
            n_vertices: 0,
            n_facets: 0,
        })
    }
}

/// The wrench of a force at a contact point, as a convenience for task specifications:
/// `(f, (c − r) × f / λ)`.
pub fn point_wrench(point: [f64; 3], force: [f64; 3], reference: &TorqueReference) -> Wrench {
    let lever = reference.lever(&nalgebra::Point3::from(point));
    let f = nalgebra::Vector3::from(force);
    let t = lever.cross(&f);
    Wrench::new(f.x, f.y, f.z, t.x, t.y, t.z)
}

#[cfg(test)]
mod tests;
