//! The incremental weakest-wrench algorithm of §6.3.3 on any [`Support`] set, for the
//! sphere TWS and for a TWS given as task wrenches, and the full-hull
//! Ferrari–Canny baselines.

use crate::Error;
use crate::gws::{Mapped, Support};
use grasp::{Bounds, Quality, QualityReport, Witness, Wrench};
use hull::{ConvexHull, HullConfig, HullError, Insertion, affine_hull};
use nalgebra::{Matrix6, SymmetricEigen};

/// Default [`QualityConfig::rel_tol`].
pub const DEFAULT_REL_TOL: f64 = 1e-3;
/// Default [`QualityConfig::abs_tol`], in N.
pub const DEFAULT_ABS_TOL: f64 = 1e-9;
/// Default [`QualityConfig::max_iterations`].
pub const DEFAULT_MAX_ITERATIONS: usize = 2000;
/// Default [`QualityConfig::zero_support`], in N.
pub const DEFAULT_ZERO_SUPPORT: f64 = 1e-12;
/// Default [`QualityConfig::rank_tol`].
pub const DEFAULT_RANK_TOL: f64 = 1e-12;
/// Default [`QualityConfig::balance_limit`]: forces and torques/λ 100 times apart in
/// scale. For contacts on a sphere about `r` with outward normals and μ = 0.5, whose
/// edge wrenches have `‖τ/λ‖ ≈ 0.45 ρ ‖f‖`, that is lever ratios `ρ = ‖c − r‖/λ`
/// above about 200 or below about 0.02.
pub const DEFAULT_BALANCE_LIMIT: f64 = 100.0;
/// The rounding of a support point or support value, and of a dot product of a unit
/// vector with a point, per unit of the largest coordinate of the points involved:
/// `256·ε` (dimensionless, about 5.7·10⁻¹⁴).
///
/// Certified bounds allow for it: a lower bound subtracts it (with the hull's
/// [`ConvexHull::offset_slack`]) and an upper bound adds it. A 6-term dot product of a
/// unit vector rounds by at most `6√6·ε` of the largest coordinate, and an exact GWS
/// support point of `k` contacts (one unit force per cone, its wrench, and their sum) by
/// a few tens of `ε` of the set's radius.
pub const POINT_ROUNDING: f64 = 256.0 * f64::EPSILON;
/// A task wrench `t` with `|u·t| ≤ HYPERPLANE_TOL · ‖t‖` counts as lying in the
/// hyperplane `u·w = 0` of a set of rank 5 (dimensionless, the sine of the angle): the
/// computed null direction `u` of the set is itself only accurate to about
/// `ε · λ_max/λ_2` (the eigenvalues of `Σ w wᵀ`), so a smaller `u·t` does not tell the
/// task wrench off the hyperplane. Such a task wrench is measured in the hyperplane.
pub const HYPERPLANE_TOL: f64 = 1e-9;
/// The relative tolerance to which a polytope's measure (the L∞ baseline) is refined:
/// its vertices are finitely many, so the bounds meet, up to the rounding that certified
/// bounds allow for (about 10⁻¹² of the largest coordinate, [`ConvexHull::offset_slack`]).
pub const POLYTOPE_REL_TOL: f64 = 1e-9;

/// Tolerances and budgets of the incremental algorithm (§6.3.3, step 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityConfig {
    /// Stop when `upper − lower ≤ max(abs_tol, rel_tol · upper)` (dimensionless).
    pub rel_tol: f64,
    /// The absolute part of the stopping rule, in N; for a task TWS, in N along the task
    /// wrench (`abs_tol / ‖t‖` on its scale, [`QualityConfig::task_converged`]).
    pub abs_tol: f64,
    /// Refinement steps after the initial hull; on reaching it the bounds still hold.
    pub max_iterations: usize,
    /// A support value at most this, in N, counts as zero: the grasp cannot push along
    /// that direction and so is not force closure.
    pub zero_support: f64,
    /// The wrench span counts as rank deficient when the smallest eigenvalue of
    /// `Σ w wᵀ` over the initial wrenches is below this times the largest (dimensionless).
    pub rank_tol: f64,
    /// How far apart in scale the force and torque blocks of the starting points may be
    /// (the ratio of their root-mean-square sizes, dimensionless) before the hull is
    /// built on balanced coordinates (see [`ball_quality`]); `∞` never balances.
    pub balance_limit: f64,
    /// The hull's own tolerance.
    pub hull: HullConfig,
    /// What the caller needs to know; the loop stops as soon as it is known.
    pub goal: Goal,
}

/// What a quality evaluation must settle before it stops.
///
/// The bounds returned are certified whatever the goal; only their width differs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Goal {
    /// The value, to `max(abs_tol, rel_tol · upper)`.
    #[default]
    Value,
    /// Only whether the grasp is force closure: stop at the first proof either way.
    ForceClosure,
    /// Only whether Q exceeds this threshold (N for the sphere TWS): stop once
    /// `lower > threshold` or `upper ≤ threshold`, or the value has converged.
    Threshold(f64),
    /// Q's bin in a histogram of bins `[i·bin_width, (i+1)·bin_width)` and its side of
    /// `threshold`: stop once both bounds fall in one bin and on one side of the
    /// threshold (as for [`Goal::Threshold`]), or the value has converged. Bins wider
    /// than `rel_tol · Q` save iterations over [`Goal::Value`].
    Histogram {
        /// The bins' width, in Q's unit; one that is not positive and finite leaves only
        /// the convergence rule.
        bin_width: f64,
        /// The threshold, in Q's unit.
        threshold: f64,
    },
}

impl Default for QualityConfig {
    fn default() -> Self {
        Self {
            rel_tol: DEFAULT_REL_TOL,
            abs_tol: DEFAULT_ABS_TOL,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            zero_support: DEFAULT_ZERO_SUPPORT,
            rank_tol: DEFAULT_RANK_TOL,
            balance_limit: DEFAULT_BALANCE_LIMIT,
            hull: HullConfig::default(),
            goal: Goal::Value,
        }
    }
}

impl QualityConfig {
    /// The same tolerances for a set `s` times smaller (`s > 0`): every value in N
    /// (`abs_tol`, `zero_support`, the goal's threshold and bin width) divided by `s`;
    /// the dimensionless ones unchanged.
    pub fn in_units_of(&self, s: f64) -> Self {
        let goal = match self.goal {
            Goal::Threshold(t) => Goal::Threshold(t / s),
            Goal::Histogram { bin_width, threshold } => {
                Goal::Histogram { bin_width: bin_width / s, threshold: threshold / s }
            }
            g @ (Goal::Value | Goal::ForceClosure) => g,
        };
        Self { abs_tol: self.abs_tol / s, zero_support: self.zero_support / s, goal, ..*self }
    }

    /// Do the bounds meet the stopping rule `upper − lower ≤ max(abs_tol, rel_tol · upper)`?
    pub fn converged(&self, lower: f64, upper: f64) -> bool {
        upper - lower <= self.abs_tol.max(self.rel_tol * upper.abs())
    }

    /// The stopping rule for the scale `s` of a task wrench of length `norm` (N):
    /// `upper − lower ≤ max(abs_tol / norm, rel_tol · upper)`, so that the absolute part
    /// is `abs_tol` N along the task wrench. (Taken on the scale itself, `abs_tol` let
    /// the bounds of a 10⁸ N task wrench, `s ≈ 10⁻⁸`, stop 7 % apart.)
    pub fn task_converged(&self, lower: f64, upper: f64, norm: f64) -> bool {
        upper - lower <= (self.abs_tol / norm).max(self.rel_tol * upper.abs())
    }

    /// Is the goal settled by these bounds (with the origin inside the inner hull)?
    fn settled(&self, lower: f64, upper: f64) -> bool {
        // Both bounds on one side of threshold `t`.
        let side = |t: f64| lower > t.max(self.zero_support) || upper <= t;
        match self.goal {
            Goal::Value => self.converged(lower, upper),
            Goal::ForceClosure => lower > self.zero_support,
            Goal::Threshold(t) => side(t) || self.converged(lower, upper),
            Goal::Histogram { bin_width, threshold } => {
                // A width that is not positive and finite never settles a bin.
                let valid = bin_width > 0.0 && bin_width.is_finite();
                let same_bin = valid && (lower / bin_width).floor() == (upper / bin_width).floor();
                (same_bin && side(threshold)) || self.converged(lower, upper)
            }
        }
    }
}

fn to_array(w: &Wrench) -> [f64; 6] {
    [w[0], w[1], w[2], w[3], w[4], w[5]]
}

fn from_array(a: &[f64; 6]) -> Wrench {
    Wrench::from_column_slice(a)
}

/// A unit direction orthogonal to the linear span of `points`, if they do not span R⁶
/// to within `rank_tol`.
///
/// The test is made with the torque block scaled so that it weighs as much as the force
/// block (equal traces of the Gram matrix's diagonal blocks), so it does not depend on
/// the torque length λ: force closure does not, and a λ far from the grasp's size must
/// not make a full span look deficient. A span whose torques (or forces) are all zero
/// is left unscaled and found deficient.
pub(crate) fn null_direction(points: &[Wrench], rank_tol: f64) -> Option<Wrench> {
    let mut gram = Matrix6::zeros();
    for w in points {
        gram += w * w.transpose();
    }
    let beta = torque_weight((0..3).map(|i| gram[(i, i)]).sum(), (3..6).map(|i| gram[(i, i)]).sum());
    let scale = Wrench::from_fn(|i, _| if i < 3 { 1.0 } else { beta });
    // D G D with D = diag(1, 1, 1, β, β, β).
    let gram = Matrix6::from_fn(|i, j| gram[(i, j)] * scale[i] * scale[j]);
    // Most spans are plainly full: λ_min ≥ 1 / tr(G⁻¹) and λ_max ≤ tr(G), so when the
    // first bound beats `rank_tol` times the second there is no null direction, and the
    // eigen-decomposition (ten times the cost of a Cholesky factor) is not needed.
    if let Some(l) = gram.cholesky().map(|c| c.unpack()) {
        // tr(G⁻¹) = ‖L⁻¹‖²_F, with L⁻¹ by forward substitution, column by column.
        let mut inv_trace = 0.0;
        for j in 0..6 {
            let mut x = [0.0f64; 6];
            for i in j..6 {
                let rhs = if i == j { 1.0 } else { 0.0 };
                let s: f64 = (j..i).map(|k| l[(i, k)] * x[k]).sum();
                x[i] = (rhs - s) / l[(i, i)];
                inv_trace += x[i] * x[i];
            }
        }
        if inv_trace.is_finite() && inv_trace > 0.0 && 1.0 / inv_trace > rank_tol * gram.trace() {
            return None;
        }
    }
    let eig = SymmetricEigen::new(gram);
    let (imin, &min) = eig.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
    let max = eig.eigenvalues.max();
    // v ⊥ D w for every w means D v ⊥ w.
    (min <= rank_tol * max).then(|| eig.eigenvectors.column(imin).component_mul(&scale).normalize())
}

/// The factor `β` that makes the torque block of the Gram matrix `Σ w wᵀ` weigh as much
/// as its force block, given their traces `Σ ‖f‖²` and `Σ ‖τ/λ‖²`; 1 when either is zero.
fn torque_weight(force: f64, torque: f64) -> f64 {
    if force > 0.0 && torque > 0.0 && (force / torque).is_finite() { (force / torque).sqrt() } else { 1.0 }
}

/// The semi-axes `diag(1, 1, 1, β, β, β)` that balance the blocks of `points`, when
/// they are more than `limit` apart in scale ([`QualityConfig::balance_limit`]).
///
/// The hull's tolerance is relative to its largest coordinate: where torques/λ are
/// 10⁵ times the forces (or 10⁻⁵ times), the small block is resolved only to about
/// 10⁻⁷ of itself and the refinement stalls short of its tolerance (6 grasps in 762 at
/// lever ratio 10⁵, with gaps up to 0.4 %). A linear map leaves the measure as it is
/// when the TWS is mapped with it, so the hull is built on the mapped points instead.
fn balance(points: &[Wrench], limit: f64) -> Option<[f64; 6]> {
    let block = |w: &Wrench, from: usize| (from..from + 3).map(|i| w[i] * w[i]).sum::<f64>();
    let beta = torque_weight(points.iter().map(|w| block(w, 0)).sum(), points.iter().map(|w| block(w, 3)).sum());
    (beta > limit || beta * limit < 1.0).then_some([1.0, 1.0, 1.0, beta, beta, beta])
}

/// Builds a full-dimensional hull of `points`; where they lie in a hyperplane, adds the
/// set's support points along its normals until they span R⁶.
fn initial_hull<S: Support>(
    space: &S,
    mut points: Vec<Wrench>,
    config: &QualityConfig,
) -> Result<ConvexHull<6>, Error> {
    for _ in 0..6 {
        let arrays: Vec<[f64; 6]> = points.iter().map(to_array).collect();
        match ConvexHull::<6>::new(&arrays, config.hull) {
            Ok(h) => return Ok(h),
            Err(HullError::LowerDimensional { .. }) | Err(HullError::TooFewPoints { .. }) => {
                let scale = arrays.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
                let normals = affine_hull(&arrays, config.hull.relative_tolerance * scale).normals();
                for n in normals {
                    let n = from_array(&n);
                    points.push(space.support(&n).1);
                    points.push(space.support(&-n).1);
                }
            }
            Err(e) => return Err(Error::Hull(e)),
        }
    }
    let arrays: Vec<[f64; 6]> = points.iter().map(to_array).collect();
    ConvexHull::<6>::new(&arrays, config.hull).map_err(|e| match e {
        HullError::LowerDimensional { affine_dim, dim } => {
            Error::Thin { missing: dim - affine_dim.min(dim), source: e }
        }
        e => Error::Hull(e),
    })
}

/// How far, in the points' unit, a facet offset of `hull` may stand off its true
/// distance through rounding: the hull's own [`ConvexHull::offset_slack`] and the
/// rounding of the support points that are its vertices.
fn certification_slack(hull: &ConvexHull<6>) -> f64 {
    hull.offset_slack() + POINT_ROUNDING * hull.largest_coordinate()
}

/// The evidence of a computed support value `support ≤ zero_support` along `direction`,
/// with the value made a certified bound: plus its rounding, [`POINT_ROUNDING`] of
/// `scale` (the largest coordinate of the points involved, or `Σ|u_i w_i|` along the
/// direction where it is known per point).
fn witness(direction: Wrench, support: f64, scale: f64) -> Witness {
    Witness { direction, support: support + POINT_ROUNDING * scale }
}

/// [`witness`] along `d`, which need not be a unit vector: the support `h` along it plus
/// its rounding `rounding`, both over `‖d‖`.
fn witness_along(d: &Wrench, h: f64, rounding: f64) -> Witness {
    let length = d.norm();
    Witness { direction: d / length, support: (h + rounding) / length }
}

/// The largest `Σ|u_i w_i|` over `points`: what a dot product with `u` rounds by, per
/// unit of [`POINT_ROUNDING`].
fn magnitude_along(u: &Wrench, points: &[Wrench]) -> f64 {
    points.iter().map(|w| u.abs().dot(&w.abs())).fold(0.0f64, f64::max)
}

/// The report of a measure on a set `s` times smaller (`s > 0`), in the set's own
/// units: bounds and witness support times `s`, rounded outward (a lower bound of 0
/// stays 0); the witness direction and the counts unchanged.
pub(crate) fn times(report: QualityReport, s: f64) -> QualityReport {
    let bounds = |b: Bounds| bounds_times(b, s);
    let quality = match report.quality {
        Quality::ForceClosure(b) => Quality::ForceClosure(bounds(b)),
        Quality::Undecided(b) => Quality::Undecided(bounds(b)),
        Quality::NotForceClosure(w) => Quality::NotForceClosure(witness_times(w, s)),
    };
    QualityReport { quality, ..report }
}

/// A witness of a set `s` times smaller, in the set's own units: the same direction,
/// its support times `s`, rounded up.
fn witness_times(w: Witness, s: f64) -> Witness {
    Witness { direction: w.direction, support: (w.support * s).next_up() }
}

/// Bounds times `s > 0`, rounded outward (a lower bound of 0 stays 0).
fn bounds_times(b: Bounds, s: f64) -> Bounds {
    let lower = b.lower * s;
    Bounds { lower: if lower > 0.0 { lower.next_down() } else { lower }, upper: (b.upper * s).next_up() }
}

/// In this crate's tests, and with the `certify` feature (which the tests of the crates
/// above this one turn on), every measure must rest on a hull that meets the invariants
/// of its lower-bound certificate ([`ConvexHull::validate`]); elsewhere nothing.
fn check_certificate(hull: Option<&ConvexHull<6>>) {
    #[cfg(any(test, feature = "certify"))]
    if let Some(h) = hull
        && let Err(e) = h.validate(false)
    {
        panic!("the inner hull breaks the certificate's invariants: {e}");
    }
    #[cfg(not(any(test, feature = "certify")))]
    let _ = hull;
}

fn report(quality: Quality, iterations: usize, hull: Option<&ConvexHull<6>>) -> QualityReport {
    check_certificate(hull);
    QualityReport {
        quality,
        iterations,
        n_vertices: hull.map_or(0, |h| h.n_vertices()),
        n_facets: hull.map_or(0, |h| h.n_facets()),
    }
}

/// Q for the sphere TWS (§6.3.3): the radius of the largest ball about the origin
/// inside the convex set `space`, by refining an inner hull at its weakest wrench.
///
/// `initial` must be points of `space` that linearly span its wrench span (e.g. four
/// edge wrenches per contact). Every hull vertex is a true point of the set, so
/// `lower` (the smallest facet distance once the origin is inside) is certified; every
/// support value is an upper bound, and the smallest seen is `upper`.
pub fn sphere_quality<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    config: &QualityConfig,
) -> Result<QualityReport, Error> {
    ball_quality(space, initial, &Wrench::zeros(), config)
}

/// The largest `k` such that `k · (c + B)` lies in `space`, where `B` is the unit ball and
/// `‖c‖ < 1`: the sphere measure for a unit ball centred at `c` instead of the origin.
///
/// This is the measure against an ellipsoid TWS once the ellipsoid has been mapped to
/// the unit ball (§6.4): `c` is the image of the ellipsoid's centre. A facet `n·w ≤ b`
/// of the inner hull admits `k ≤ b / (1 + n·c)`, and a support value `h(u)` bounds `k`
/// by `h(u) / (1 + u·c)`; with `c = 0` this is [`sphere_quality`].
///
/// Where the force and torque blocks of `initial` are more than
/// [`QualityConfig::balance_limit`] apart in scale, the hull is built on the set mapped
/// by `D = diag(1, 1, 1, β, β, β)`, which balances them, and the ball becomes the
/// ellipsoid `D (c + B)`: a mapped facet `n·x ≤ b` admits `k ≤ b / (‖D n‖ + n·D c)`,
/// and a support value along `n` is one along `D n` before the map. The hull's
/// combinatorics do not change under a linear map, so in exact arithmetic this is the
/// same computation; in floating point it keeps the small block resolved, where the
/// hull's tolerance (relative to its largest coordinate) would otherwise stall the
/// refinement short of `rel_tol` (at lever ratio 10⁵, 6 grasps in 762 stopped with
/// gaps up to 0.4 %; none does now).
pub fn ball_quality<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    center: &Wrench,
    config: &QualityConfig,
) -> Result<QualityReport, Error> {
    ball_quality_traced(space, initial, center, config, &mut |_| {})
}

/// One refinement step of [`ball_quality_traced`], as its bounds stood when the step's
/// support point had been computed (before it was added to the hull).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The step's number, from 0 (the initial hull).
    pub iteration: usize,
    /// The certified lower bound so far; 0 while the origin is not yet known inside.
    pub lower: f64,
    /// The smallest support value so far: the certified upper bound.
    pub upper: f64,
    /// Live facets of the inner hull.
    pub n_facets: usize,
    /// The initial hull's facets plus those every insertion so far created, the ones
    /// that have died since included: the measure of the algorithm's work.
    pub created: usize,
}

/// [`ball_quality`], calling `observe` at every refinement step that does not end in
/// `NotForceClosure`: convergence traces for studies of the algorithm. The steps depend
/// on the goal and the tolerances only through where they stop, so a trace to a tight
/// tolerance holds every looser run as its prefix. Decisions without a hull (a rank
/// deficient wrench span, and the force-closure test of a closure-only goal when it
/// decides) take no steps.
pub fn ball_quality_traced<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    center: &Wrench,
    config: &QualityConfig,
    observe: &mut dyn FnMut(&Step),
) -> Result<QualityReport, Error> {
    if let Some(&value) = center.iter().find(|x| !x.is_finite()) {
        return Err(Error::NonFiniteCenter { value });
    }
    if center.norm() >= 1.0 {
        return Err(Error::CenterOutside { norm: center.norm() });
    }
    if let Some(u) = null_direction(&initial, config.rank_tol) {
        // The set lies in the hyperplane u·w = 0 (it contains the origin), so no wrench
        // along ±u can be resisted: said only when the set's own support confirms it.
        // A set that is thin along u but reaches out both ways goes to the hull.
        let (hp, wp) = space.support(&u);
        let (hm, wm) = space.support(&-u);
        let (direction, support) = if hp <= hm { (u, hp) } else { (-u, hm) };
        if support <= config.zero_support {
            let scale = initial.iter().chain([&wp, &wm]).map(|w| w.amax()).fold(0.0, f64::max);
            return Ok(report(Quality::NotForceClosure(witness(direction, support, scale)), 0, None));
        }
    }
    // Force closure alone: Wolfe's minimum-norm-point iteration usually decides it with
    // a few support queries and no hull; where it cannot, the hull does.
    let closure_only = match config.goal {
        Goal::ForceClosure => true,
        Goal::Threshold(t) => t <= config.zero_support,
        Goal::Value | Goal::Histogram { .. } => false,
    };
    if closure_only && let Some(decided) = crate::closure::force_closure(space, &initial, center, config.zero_support) {
        return Ok(decided);
    }
    let reach = 1.0 - center.norm();
    match balance(&initial, config.balance_limit) {
        None => refine(space, initial, center, None, reach, config, observe),
        Some(axes) => {
            let map = Matrix6::from_diagonal(&Wrench::from(axes));
            let initial = initial.iter().map(|w| map * w).collect();
            refine(&Mapped::new(space, map), initial, &(map * center), Some(axes), reach, config, observe)
        }
    }
}

/// The refinement loop of [`ball_quality_traced`] on `space`, for the ball `c + B` or,
/// with `axes`, for the ellipsoid `c + diag(axes)·B` of a space mapped by `diag(axes)`
/// (bounds and witnesses are given for the unmapped space). `reach` is `1 − ‖c‖` of the
/// ball before the map.
fn refine<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    center: &Wrench,
    axes: Option<[f64; 6]>,
    reach: f64,
    config: &QualityConfig,
    observe: &mut dyn FnMut(&Step),
) -> Result<QualityReport, Error> {
    let mut hull = initial_hull(space, initial, config)?;
    match axes {
        Some(axes) => hull.set_ellipsoid(to_array(center), axes)?,
        None if center.norm() > 0.0 => hull.set_ball_center(to_array(center))?,
        None => {}
    }
    let (least, most) = axes.map_or((1.0, 1.0), |a| {
        (a.iter().copied().fold(f64::INFINITY, f64::min), a.iter().copied().fold(0.0, f64::max))
    });
    let mut upper = f64::INFINITY;
    let mut lower = 0.0f64;
    let mut inside = false;
    let mut created = hull.n_facets();
    // A facet admits `k ≤ (b − s) / (‖D n‖ + n·D c)` with `s` the rounding of its offset
    // and of its vertices (`‖D n‖ + n·D c ≥ ‖D n‖ (1 − ‖c‖)` and `‖D n‖ ≥ min D`, with
    // D = I for the ball), and a support value is below the true one by at most the
    // rounding of the points.
    let shrink = 1.0 / (least * reach);
    for iteration in 0..=config.max_iterations {
        let rounding = POINT_ROUNDING * hull.largest_coordinate();
        let slack = certification_slack(&hull) * shrink;
        // A facet through the origin to rounding (offset ≤ zero_support) does not prove
        // the origin inside: it may lie on the boundary, as for contacts on one face.
        // Once it is inside it stays so: the hull only grows. (A mapped facet's distance
        // before the map is at least its offset over `max D`.)
        inside = inside || (hull.nearest_facet().offset - slack) / most > config.zero_support;
        // Once the origin is inside, refine the facet that limits k most.
        let (b, id, normal) = if inside {
            let (f, b) = hull.limiting_facet();
            (b, f.id, *f.normal)
        } else {
            let f = hull.nearest_facet();
            (f.offset, f.id, *f.normal)
        };
        let u = from_array(&normal);
        let (h, w) = space.support(&u);
        // The direction before the map, `D u`, and its length.
        let (direction, width) = match axes {
            None => (u, u.norm()),
            Some(a) => {
                let d = u.component_mul(&Wrench::from(a));
                (d / d.norm(), d.norm())
            }
        };
        let support = if axes.is_some() { h / width } else { h };
        if support <= config.zero_support {
            let witness = witness(direction, h / width, hull.largest_coordinate() / width);
            return Ok(report(Quality::NotForceClosure(witness), iteration, Some(&hull)));
        }
        // Where the nearest facet passes the origin and the set only nearly fails to
        // reach out along its normal, a direction it does not reach along at all may be
        // close by (see `push_off`). A mapped direction `d` is `D d` before the map.
        let largest = hull.largest_coordinate();
        let before = |d: &Wrench| axes.map_or(*d, |a| d.component_mul(&Wrench::from(a)));
        if !inside
            && b <= slack
            && let Some(witness) = push_off(
                (u, w),
                &|d| {
                    let (h, w) = space.support(d);
                    (*d, h, w)
                },
                |d, h| {
                    let e = before(d);
                    let width = e.norm();
                    if e.dot(&direction) < 0.5 * width {
                        Push::Stop
                    } else if h / width <= config.zero_support {
                        Push::Found(witness_along(&e, h, POINT_ROUNDING * largest))
                    } else {
                        Push::Further
                    }
                },
            )
        {
            return Ok(report(Quality::NotForceClosure(witness), iteration, Some(&hull)));
        }
        upper = upper.min((h + rounding) / (width + u.dot(center)));
        if inside {
            lower = lower.max(b - slack);
        }
        observe(&Step { iteration, lower, upper, n_facets: hull.n_facets(), created });
        if inside && config.settled(lower, upper) {
            return Ok(report(Quality::ForceClosure(Bounds { lower, upper }), iteration, Some(&hull)));
        }
        if iteration == config.max_iterations {
            break;
        }
        match hull.add_point_near(to_array(&w), Some(id)) {
            Ok(Insertion::Added { new_facets }) => created += new_facets,
            // The support point is within the hull's tolerance of the facet: the facet is
            // as far out as the set reaches, to rounding.
            Ok(Insertion::Inside) | Err(HullError::Degenerate { .. }) => {
                let bounds = Bounds { lower, upper: upper.max(lower) };
                let q = if inside { Quality::ForceClosure(bounds) } else { Quality::Undecided(bounds) };
                return Ok(report(q, iteration, Some(&hull)));
            }
            Err(e) => return Err(Error::Hull(e)),
        }
    }
    let bounds = Bounds { lower, upper };
    let q = if lower > config.zero_support { Quality::ForceClosure(bounds) } else { Quality::Undecided(bounds) };
    Ok(report(q, config.max_iterations, Some(&hull)))
}

/// The quality for a TWS given as task wrenches `t_j` (§6.3.3, "The Algorithm for a
/// Given TWS"): `min_j` of the largest `s` with `s·t_j` in the set, dimensionless.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskQuality {
    /// Certified bounds on `min_j s_j`.
    pub bounds: Bounds,
    /// The index of the task wrench with the smallest lower bound.
    pub worst: usize,
    /// Per task wrench, certified bounds on its `s_j`.
    pub per_task: Vec<Bounds>,
    /// The proof that a task wrench cannot be resisted, when one was found.
    pub unresisted: Option<Unresisted>,
    /// Refinement steps.
    pub iterations: usize,
    /// Vertices of the final inner hull.
    pub n_vertices: usize,
    /// Facets of the final inner hull.
    pub n_facets: usize,
    /// Whether the bounds meet the stopping rule ([`QualityConfig::task_converged`],
    /// with the longest task wrench's length): true for a proof that a task is not
    /// resisted, false for bounds left apart (the hull found its support points within
    /// its tolerance, or the iteration budget ran out).
    pub converged: bool,
}

impl TaskQuality {
    /// The measure of a set `s` times smaller (`s > 0`), in the set's own units: every
    /// bound and witness support times `s`, rounded outward.
    pub(crate) fn times(self, s: f64) -> Self {
        let bounds = |b: Bounds| bounds_times(b, s);
        let unresisted = self.unresisted.map(|u| Unresisted { witness: witness_times(u.witness, s), ..u });
        Self {
            bounds: bounds(self.bounds),
            per_task: self.per_task.into_iter().map(bounds).collect(),
            unresisted,
            ..self
        }
    }

    /// Whether the grasp resists every task wrench: `Some(false)` with a proof in
    /// [`TaskQuality::unresisted`], `Some(true)` when the certified `lower` is positive,
    /// and `None` (undecided) otherwise.
    pub fn resists(&self) -> Option<bool> {
        if self.unresisted.is_some() {
            Some(false)
        } else if self.bounds.lower > 0.0 {
            Some(true)
        } else {
            None
        }
    }
}

/// The evidence that task wrench `t_task` cannot be resisted: along
/// `witness.direction` (a unit `u` with `u·t_task > 0`) the set reaches at most
/// `witness.support`, a certified bound, so `s_task ≤ witness.support / (u·t_task)`.
///
/// It is given where the computed support makes the largest wrench `s·t_task` the grasp
/// can apply at most [`QualityConfig::zero_support`] in size (N): as for the sphere
/// measure, such a support counts as zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unresisted {
    /// The index of the task wrench.
    pub task: usize,
    /// The direction and its certified support, in the grasp's own wrench space.
    pub witness: Witness,
}

/// The certified bound `s ≤ (h + r)/(u·t)` on a task scale from a support value `h`
/// along `u` (rounding `r`), with `u·t` taken at its least after its own rounding
/// ([`POINT_ROUNDING`] of `Σ|u_i t_i|`); and
/// whether the computed values prove the task wrench unresisted (see [`Unresisted`]):
/// `h ≤ zero_support·(u·t)/‖t‖`. `None` where `u·t` may not be positive.
fn task_limit(u: &Wrench, h: f64, rounding: f64, t: &Wrench, norm: f64, zero_support: f64) -> Option<(f64, bool)> {
    let along = u.dot(t) - POINT_ROUNDING * u.abs().dot(&t.abs());
    (along > 0.0).then(|| ((h + rounding) / along, h * norm <= zero_support * along))
}

/// Computes [`TaskQuality`] by ray shooting against the inner hull, refining the ray of
/// the currently weakest task wrench. The origin belongs to the GWS (every finger may
/// push with zero force), so it is added to the inner hull. Blocks far apart in scale
/// are balanced as in [`ball_quality`], the task wrenches mapped with the set (a scale
/// `s` with `s·t` in the set is the same after a linear map of both).
///
/// A set whose starting points span fewer than six dimensions, and whose support along
/// a null direction `±u` is at most `zero_support`, bounds each task wrench off that
/// hyperplane by its support along `±u` (and proves it unresisted where that support is
/// zero); the task wrenches in the hyperplane (to [`HYPERPLANE_TOL`]) are measured in
/// it. Their bounds are those of the set projected onto the hyperplane, which it lies
/// within `zero_support` of: the set's own when it lies in it exactly (two antipodal
/// fingers have no torque about their line at all); the upper bounds hold for the set
/// itself in any case.
pub fn task_quality<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    tasks: &[Wrench],
    config: &QualityConfig,
) -> Result<TaskQuality, Error> {
    if tasks.is_empty() {
        return Err(Error::EmptyTask);
    }
    for (index, t) in tasks.iter().enumerate() {
        if let Some(&value) = t.iter().find(|x| !x.is_finite()) {
            return Err(Error::NonFiniteTask { index, value });
        }
        if t.norm() == 0.0 {
            return Err(Error::ZeroTask { index });
        }
    }
    task_quality_in(space, initial, tasks, config, &[])
}

/// [`task_quality`] on a set thickened along the orthonormal directions `thick` (see
/// [`in_hyperplane`]), or on the set itself when there are none.
fn task_quality_in<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    tasks: &[Wrench],
    config: &QualityConfig,
    thick: &[Wrench],
) -> Result<TaskQuality, Error> {
    let norms: Vec<f64> = tasks.iter().map(|t| t.norm()).collect();
    let per_task = vec![Bounds { lower: 0.0, upper: f64::INFINITY }; tasks.len()];
    if let Some(u) = null_direction(&initial, config.rank_tol) {
        let ((hp, wp), (hm, wm)) = (space.support(&u), space.support(&-u));
        if hp.max(hm) <= config.zero_support {
            return in_hyperplane(space, initial, tasks, u, [(hp, wp), (hm, wm)], config, thick);
        }
    }
    // The scale `s` of a task wrench is the same for the set and task mapped by one
    // linear map: where the blocks are far apart in scale, the hull is built on balanced
    // coordinates (see `balance`).
    match balance(&initial, config.balance_limit) {
        None => shoot(space, initial, tasks, &norms, per_task, config, &|v| flatten(v, thick)),
        Some(axes) => {
            let map = Matrix6::from_diagonal(&Wrench::from(axes));
            let initial = initial.iter().map(|w| map * w).collect();
            let tasks: Vec<Wrench> = tasks.iter().map(|t| map * t).collect();
            let mapped = Mapped::new(space, map);
            // A mapped direction `v` is `D v` before the map, flattened there.
            let inverse = Wrench::from(axes.map(|a| 1.0 / a));
            let sharpen =
                |v: &Wrench| if thick.is_empty() { *v } else { flatten(&(map * v), thick).component_mul(&inverse) };
            let mut q = shoot(&mapped, initial, &tasks, &norms, per_task, config, &sharpen)?;
            if let Some(u) = &mut q.unresisted {
                u.witness = mapped.unmap_witness(&u.witness);
            }
            Ok(q)
        }
    }
}

/// `v` with its components along the orthonormal directions `thick` taken out.
fn flatten(v: &Wrench, thick: &[Wrench]) -> Wrench {
    thick.iter().fold(*v, |v, d| v - d * d.dot(&v))
}

/// [`task_quality`] for a set that lies in the hyperplane `u·w = 0`, to `zero_support`
/// (`support` along `u` and `−u`, with their points). A task wrench off the hyperplane
/// is bounded by the set's support along `±u`, and proved unresisted where that makes
/// the wrench the grasp can apply along it at most `zero_support`. The task wrenches in
/// it (to [`HYPERPLANE_TOL`]) are measured on `set + [−a, a]·u`, full-dimensional along
/// `u`, with `a` the largest starting point's length: `s·t = g + c·u` with `g` in the
/// set has `c = −u·g` there, so the value is the set's own when it lies in the
/// hyperplane exactly, and that of its projection onto the hyperplane otherwise (which
/// it lies within `zero_support` of). A set of lower rank is thickened again, one
/// direction at a time.
fn in_hyperplane<S: Support>(
    space: &S,
    mut initial: Vec<Wrench>,
    tasks: &[Wrench],
    u: Wrench,
    support: [(f64, Wrench); 2],
    config: &QualityConfig,
    thick: &[Wrench],
) -> Result<TaskQuality, Error> {
    let [(hp, wp), (hm, wm)] = support;
    let norms: Vec<f64> = tasks.iter().map(|t| t.norm()).collect();
    let rounding = POINT_ROUNDING * initial.iter().chain([&wp, &wm]).map(|w| w.amax()).fold(0.0, f64::max);
    let mut per_task = vec![Bounds { lower: 0.0, upper: f64::INFINITY }; tasks.len()];
    // The proof with the smallest bound on its task's scale.
    let mut unresisted: Option<(f64, Unresisted)> = None;
    let mut in_plane = Vec::new();
    for (j, (b, t)) in per_task.iter_mut().zip(tasks).enumerate() {
        if u.dot(t).abs() <= HYPERPLANE_TOL * norms[j] {
            in_plane.push(j);
            continue;
        }
        for (direction, h) in [(u, hp), (-u, hm)] {
            if let Some((limit, zero)) = task_limit(&direction, h, rounding, t, norms[j], config.zero_support) {
                b.upper = limit;
                if zero && unresisted.is_none_or(|(least, _)| limit < least) {
                    let witness = Witness { direction, support: h + rounding };
                    unresisted = Some((limit, Unresisted { task: j, witness }));
                }
            }
        }
    }
    let a = initial.iter().map(|w| w.norm()).fold(0.0, f64::max);
    // `u` made orthogonal to the directions thickened already (it nearly is: they are
    // in the span of the starting points).
    let fresh = flatten(&u, thick);
    // A task off the hyperplane proved unresisted settles the measure already.
    let open = unresisted.is_none() && !in_plane.is_empty();
    if open && a > 0.0 && a.is_finite() && thick.len() < 6 && fresh.norm() > 0.5 {
        let u = fresh.normalize();
        initial.extend([u * a, -u * a]);
        let sub: Vec<Wrench> = in_plane.iter().map(|&j| tasks[j]).collect();
        let thick: Vec<Wrench> = thick.iter().copied().chain([u]).collect();
        let q = task_quality_in(&Thickened { inner: space, u, a }, initial, &sub, config, &thick)?;
        for (k, &j) in in_plane.iter().enumerate() {
            per_task[j] = q.per_task[k];
        }
        // (No task off the hyperplane was proved unresisted.) A witness of the thickened
        // set is one of the set, which it contains.
        let unresisted = q.unresisted.map(|r| Unresisted { task: in_plane[r.task], ..r });
        return Ok(TaskQuality {
            n_vertices: q.n_vertices,
            n_facets: q.n_facets,
            ..finish_task(per_task, unresisted, q.iterations, None, &norms, config)
        });
    }
    Ok(finish_task(per_task, unresisted.map(|u| u.1), 0, None, &norms, config))
}

/// `inner + [−a, a]·u`, for [`in_hyperplane`].
struct Thickened<'a> {
    inner: &'a dyn Support,
    u: Wrench,
    a: f64,
}

impl Support for Thickened<'_> {
    fn support(&self, v: &Wrench) -> (f64, Wrench) {
        let (h, w) = self.inner.support(v);
        let along = self.u.dot(v);
        let side = if along >= 0.0 { self.a } else { -self.a };
        (h + side * along, w + self.u * side)
    }
}

/// What [`push_off`] makes of a pushed direction.
enum Push<R> {
    /// A witness: stop with it.
    Found(R),
    /// Push further.
    Further,
    /// Pushed too far: give up.
    Stop,
}

/// A direction along which the set does not reach out at all, sought from a normal `u`
/// along which it only nearly fails to (support point `w`), by the relaxation method for
/// the inequalities `e·x ≤ 0` over the set's points: at most [`PUSH_STEPS`] steps
/// `e ← e − ω·(h(e)/‖w‖²)·w`, each off the current support point `w`, with
/// `ω = PUSH_RELAXATION`. `support` takes each vector to the direction tried (sharpened,
/// for a thickened set), the set's support along it and its support point; `judge`
/// takes the direction and its support and says whether it is a witness, whether to go
/// on, or whether the direction has strayed too far.
///
/// Why: where the set is round where it touches the origin (friction cones tangent to
/// the plane of the wrench it cannot give), the facets of an inner hull by the origin
/// are chords, whose normals approach the witness without reaching it: the support fell
/// about 4 times per step, and the hull found its support point within its tolerance
/// first, at about 4·10⁻¹¹ N. The witnesses may form a cone of lower dimension (two
/// opposite fingers' tangent forces cancel, so the set holds a line), which a search
/// along one direction misses; the relaxation method converges to it.
fn push_off<R>(
    (u, w): (Wrench, Wrench),
    support: &dyn Fn(&Wrench) -> (Wrench, f64, Wrench),
    mut judge: impl FnMut(&Wrench, f64) -> Push<R>,
) -> Option<R> {
    let (mut e, mut h, mut w) = (u, u.dot(&w), w);
    for _ in 0..PUSH_STEPS {
        let reach = w.norm_squared();
        let step = PUSH_RELAXATION * h / reach;
        if !(step > 0.0 && step.is_finite()) {
            return None;
        }
        let (d, hd, wd) = support(&(e - w * step));
        match judge(&d, hd) {
            Push::Found(r) => return Some(r),
            Push::Stop => return None,
            Push::Further => (e, h, w) = (d, hd, wd),
        }
    }
    None
}

/// The most steps [`push_off`] takes.
const PUSH_STEPS: usize = 64;
/// The relaxation factor of [`push_off`]'s steps, in `(0, 2)`: above 1, each step goes
/// past the half-space's boundary.
const PUSH_RELAXATION: f64 = 1.5;

/// Whether a task's bounds are final: they meet the tolerance for a task wrench of
/// length `norm`, with the task resisted.
fn settles(b: &Bounds, norm: f64, config: &QualityConfig) -> bool {
    b.lower > 0.0 && config.task_converged(b.lower, b.upper, norm)
}

/// The ray-shooting loop of [`task_quality`], from the trivial bounds `per_task`;
/// `norms` are the task wrenches' lengths before any map. `sharpen` takes a direction
/// to one along which the set does not reach out by its thickening (the identity for a
/// set not thickened): the witness of a task the set cannot resist is sought there.
fn shoot<S: Support>(
    space: &S,
    initial: Vec<Wrench>,
    tasks: &[Wrench],
    norms: &[f64],
    mut per_task: Vec<Bounds>,
    config: &QualityConfig,
    sharpen: &dyn Fn(&Wrench) -> Wrench,
) -> Result<TaskQuality, Error> {
    let n = tasks.len();
    let longest = norms.iter().copied().fold(0.0, f64::max);
    let mut points = initial;
    let origin = points.len() as u32;
    points.push(Wrench::zeros());
    let mut hull = initial_hull(space, points, config)?;
    // The live facets through the origin, where a ray that cannot go out at all leaves.
    let mut at_origin: Vec<([f64; 6], usize)> =
        hull.facets().filter(|f| f.vertices.contains(&origin)).map(|f| (*f.normal, f.id)).collect();
    // `done`: the task's bounds have converged; `stuck`: its exit facet is as far out as
    // the set reaches, to rounding.
    let mut done = vec![false; n];
    let mut stuck = vec![false; n];
    // A task's lower bound is refreshed lazily: only when it is the smallest and the hull
    // has grown since it was computed. `version` counts insertions.
    let mut version = 1u64;
    let mut seen = vec![0u64; n];
    // Per task: the exit facet's normal and id, and whether the exit may be at the
    // origin (its certified `s` is 0).
    let mut exit_of: Vec<Option<([f64; 6], usize, bool)>> = vec![None; n];
    // The facets each insertion created: `born[v - 2]` for version `v` (the first
    // insertion makes version 2).
    let mut born: Vec<Vec<usize>> = Vec::new();
    // The version at which every task's lower bound was last taken from a scan of all
    // facets (0: never).
    let mut certified_at = 0u64;
    // The proof that a task is not resisted with the smallest bound on its scale.
    let mut unresisted: Option<(f64, Unresisted)> = None;
    let mut iteration = 0;
    loop {
        let lower = per_task.iter().map(|b| b.lower).fold(f64::INFINITY, f64::min);
        let upper = per_task.iter().map(|b| b.upper).fold(f64::INFINITY, f64::min);
        // A task proved unresisted settles the measure: Q is at most its scale. Bounds
        // that meet at 0 without that proof settle nothing (as for the sphere measure,
        // which goes on until the origin is proved inside or a witness is found).
        let settled =
            unresisted.is_some() || (upper.is_finite() && lower > 0.0 && config.task_converged(lower, upper, longest));
        // Work on the task wrench with the smallest lower bound that can still improve.
        let next = (iteration < config.max_iterations && !settled)
            .then(|| (0..n).filter(|&j| !done[j]).min_by(|&a, &b| per_task[a].lower.total_cmp(&per_task[b].lower)))
            .flatten();
        let Some(j) = next else {
            // Before stopping, every task's lower bound is taken again from all the
            // facets: the searches among new facets below choose which task to refine,
            // but the bounds returned rest on full scans alone. On ordinary grasps the
            // two agree; where rounding leaves the hull not quite convex (wrench
            // coordinates 10⁴ times apart and more) a search among the new facets can
            // miss an old one that the ray still crosses first.
            if certified_at == version {
                break;
            }
            let slack = certification_slack(&hull);
            let rays: Vec<[f64; 6]> = tasks.iter().map(to_array).collect();
            for (k, exit) in ray_exits(hull.facets(), &rays, slack).into_iter().enumerate() {
                let Some(exit) = exit else {
                    return Err(Error::NoRayExit { task: k });
                };
                exit_of[k] = Some((exit.normal, exit.id, exit.certified <= 0.0));
                seen[k] = version;
                per_task[k].lower = exit.certified;
                done[k] = stuck[k] || settles(&per_task[k], norms[k], config);
            }
            certified_at = version;
            continue;
        };
        if seen[j] != version {
            // The hull only grows, so while the exit facet is still on it the ray still
            // leaves through it at the same point.
            if let Some((normal, id, _)) = exit_of[j]
                && hull.facet(id).is_some_and(|f| *f.normal == normal)
            {
                seen[j] = version;
                continue;
            }
            // Ray exit: the facet that the ray s·t crosses first. Once the exit facet has
            // died, its point is inside the hull and the ray leaves farther out, through
            // a facet created since, so only those are searched. An exit at the origin
            // is at a vertex that many facets share: when one of them dies, another old
            // one may still face the ray (searching the new facets alone once found
            // s = 0.12 for a task the grasp cannot resist at all), so the facets through
            // the origin are searched too.
            let t = to_array(&tasks[j]);
            let slack = certification_slack(&hull);
            let mut exit = None;
            if let Some((_, _, from_origin)) = exit_of[j] {
                let born = born[seen[j] as usize - 1..].iter().flatten().filter_map(|&id| hull.facet(id));
                let old = at_origin.iter().filter(|_| from_origin).filter_map(|&(_, id)| hull.facet(id));
                exit = ray_exit(born.chain(old), &t, slack);
            }
            if exit.is_none() {
                exit = ray_exit(hull.facets(), &t, slack);
            }
            let Some(exit) = exit else {
                return Err(Error::NoRayExit { task: j });
            };
            exit_of[j] = Some((exit.normal, exit.id, exit.certified <= 0.0));
            seen[j] = version;
            let b = &mut per_task[j];
            b.lower = b.lower.max(exit.certified);
            continue;
        }
        let (normal, exit_id, from_origin) = exit_of[j].expect("set when seen");
        let u = from_array(&normal);
        let (h, w) = space.support(&u);
        let b = &mut per_task[j];
        // `s·(u·t) ≤ h(u)`, with the rounding of the support value and of `u·t`.
        let rounding = POINT_ROUNDING * hull.largest_coordinate().max(w.amax());
        let mut limit = task_limit(&u, h, rounding, &tasks[j], norms[j], config.zero_support);
        let mut witness = Witness { direction: u, support: h + rounding };
        // On a thickened set, a normal that leans along the thickening sees its far side;
        // the same normal without that lean bounds `s` too, and may prove it zero.
        let mut best = (u, w);
        let v = sharpen(&u);
        if v != u && v.norm() > 0.0 {
            let (hv, wv) = space.support(&v);
            let sharp = task_limit(&v, hv, rounding, &tasks[j], norms[j], config.zero_support);
            if let Some(sharp) = sharp
                && limit.is_none_or(|l| sharp.0 < l.0)
            {
                limit = Some(sharp);
                witness = witness_along(&v, hv, rounding);
                best = (v, wv);
            }
        }
        // A ray that leaves at the origin through a facet whose normal only nearly
        // touches the set (a chord of a round cone through the origin) converges to the
        // tangent, where the support is zero, without reaching it: a direction the set
        // does not reach along at all is sought near the normal (see `push_off`).
        let t = &tasks[j];
        let along = best.0.dot(t);
        if from_origin
            && let Some((_, false)) = limit
            && let Some(pushed) = push_off(
                best,
                &|x| {
                    let d = sharpen(x);
                    let (h, w) = space.support(&d);
                    (d, h, w)
                },
                |d, h| {
                    if d.dot(t) <= 0.5 * along {
                        return Push::Stop;
                    }
                    match task_limit(d, h, rounding, t, norms[j], config.zero_support) {
                        Some(l @ (_, true)) => Push::Found((l, witness_along(d, h, rounding))),
                        _ => Push::Further,
                    }
                },
            )
        {
            (limit, witness) = (Some(pushed.0), pushed.1);
        }
        if let Some((limit, _)) = limit {
            b.upper = b.upper.min(limit);
        }
        if b.upper < b.lower {
            // Rounding: the exit facet is as far out as the set reaches.
            b.lower = b.upper;
        }
        if let Some((limit, true)) = limit {
            // The grasp pushes along `u` with next to nothing: the task is not resisted.
            if unresisted.is_none_or(|(least, _)| limit < least) {
                unresisted = Some((limit, Unresisted { task: j, witness }));
            }
            done[j] = true;
            continue;
        }
        if settles(b, norms[j], config) {
            done[j] = true;
            continue;
        }
        iteration += 1;
        match hull.add_point_near(to_array(&w), Some(exit_id)) {
            Ok(Insertion::Added { .. }) => {
                version += 1;
                let new = hull.last_new_facets().to_vec();
                at_origin.retain(|&(normal, id)| hull.facet(id).is_some_and(|f| *f.normal == normal));
                at_origin.extend(
                    new.iter()
                        .filter_map(|&id| hull.facet(id))
                        .filter(|f| f.vertices.contains(&origin))
                        .map(|f| (*f.normal, f.id)),
                );
                born.push(new);
            }
            Ok(Insertion::Inside) | Err(HullError::Degenerate { .. }) => {
                done[j] = true;
                stuck[j] = true;
            }
            Err(e) => return Err(Error::Hull(e)),
        }
    }
    Ok(finish_task(per_task, unresisted.map(|u| u.1), iteration, Some(&hull), norms, config))
}

/// Where the ray `s·t` (s ≥ 0) leaves the hull, from [`ray_exit`].
struct RayExit {
    /// The facet it crosses first among those scanned, by its stored hyperplane.
    normal: [f64; 6],
    id: usize,
    /// A certified lower bound on the ray's exit `s`: the smallest `(b − slack)/(n·t)`
    /// over the facets scanned that may face the ray, with `n·t` rounded up by its own
    /// rounding, or 0 where a facet through the origin (to the slack) may cross the ray
    /// at least that far out. The ray leaves through one of them, at a point `x` of its
    /// simplex with `n·x ≥ b − slack`.
    certified: f64,
}

/// The first facet the ray `s·t` (s ≥ 0) crosses among `facets`, whose offsets may be
/// off by up to `slack`.
fn ray_exit<'a>(facets: impl Iterator<Item = hull::FacetRef<'a, 6>>, t: &[f64; 6], slack: f64) -> Option<RayExit> {
    ray_exits(facets, std::slice::from_ref(t), slack).pop().flatten()
}

/// [`ray_exit`] for many rays in one pass over the facets.
fn ray_exits<'a>(
    facets: impl Iterator<Item = hull::FacetRef<'a, 6>>,
    rays: &[[f64; 6]],
    slack: f64,
) -> Vec<Option<RayExit>> {
    let mut best: Vec<Option<(f64, [f64; 6], usize)>> = vec![None; rays.len()];
    let mut certified = vec![f64::INFINITY; rays.len()];
    // The farthest out a ray may cross a facet through the origin (to rounding) that it
    // runs away from: see below.
    let mut near_origin = vec![0.0f64; rays.len()];
    // What `n·t` rounds by, for a unit `n`.
    let dot_rounding: Vec<f64> =
        rays.iter().map(|t| POINT_ROUNDING * t.iter().fold(0.0f64, |m, x| m.max(x.abs()))).collect();
    for f in facets {
        let (b, cb) = (f.offset.max(0.0), (f.offset - slack).max(0.0));
        for ((((t, best), certified), near_origin), r) in
            rays.iter().zip(&mut best).zip(&mut certified).zip(&mut near_origin).zip(&dot_rounding)
        {
            let nt: f64 = (0..6).map(|k| f.normal[k] * t[k]).sum();
            if nt > 0.0 {
                let s = b / nt;
                if best.is_none_or(|x| s < x.0) {
                    *best = Some((s, *f.normal, f.id));
                }
            }
            // The exact `n·t` is at most `nt + r`. Where that is positive, the ray
            // crosses the facet's simplex, if at all, at `s ≥ (b − slack)/(nt + r)`.
            // Where it is not, a crossing needs `s·(n·t) ≥ b − slack`, which only a facet
            // through the origin to rounding (`b ≤ slack`) allows, and only at
            // `s ≤ (slack − b)/|nt + r|`.
            if nt + r > 0.0 {
                *certified = certified.min(cb / (nt + r));
            } else if f.offset <= slack {
                *near_origin = near_origin.max((slack - f.offset) / -(nt + r));
            }
        }
    }
    // The certificate: were `s·t` outside the points' hull for some `s` below the bound
    // (and above every `near_origin` crossing), the segment to it from the interior point
    // would cross the closed surface of facet simplices at a facet it faces, whose bound
    // is above `s`. So a bound not above the farthest `near_origin` crossing proves
    // nothing beyond 0.
    best.into_iter()
        .zip(certified)
        .zip(near_origin)
        .map(|((b, certified), near)| {
            let certified = if certified > near { certified } else { 0.0 };
            b.map(|(_, normal, id)| RayExit { normal, id, certified })
        })
        .collect()
}

/// The measure from each task's bounds; `norms` are the task wrenches' lengths.
fn finish_task(
    per_task: Vec<Bounds>,
    unresisted: Option<Unresisted>,
    iterations: usize,
    hull: Option<&ConvexHull<6>>,
    norms: &[f64],
    config: &QualityConfig,
) -> TaskQuality {
    check_certificate(hull);
    let worst = (0..per_task.len()).min_by(|&a, &b| per_task[a].lower.total_cmp(&per_task[b].lower)).unwrap_or(0);
    let lower = per_task.iter().map(|b| b.lower).fold(f64::INFINITY, f64::min);
    let upper = per_task.iter().map(|b| b.upper).fold(f64::INFINITY, f64::min);
    let longest = norms.iter().copied().fold(0.0, f64::max);
    let converged = unresisted.is_some() || (lower > 0.0 && config.task_converged(lower, upper, longest));
    TaskQuality {
        bounds: Bounds { lower, upper },
        worst,
        per_task,
        unresisted,
        iterations,
        n_vertices: hull.map_or(0, |h| h.n_vertices()),
        n_facets: hull.map_or(0, |h| h.n_facets()),
        converged,
    }
}

/// Ferrari–Canny ε of a polytope given by its points: the smallest facet distance of
/// the full hull when it holds the origin in its interior.
///
/// `zero_support` plays the role it has in [`QualityConfig`]. Points whose force and
/// torque blocks are far apart in scale are balanced as in [`ball_quality`]; then the
/// lower bound is the smallest `(b − s)/‖D n‖` over the mapped facets, and the upper
/// bound's rounding is taken per point along the direction, not from the largest
/// coordinate. No points is [`Error::NoPoints`].
pub fn full_hull_quality(points: &[Wrench], config: &QualityConfig) -> Result<QualityReport, Error> {
    if points.is_empty() {
        return Err(Error::NoPoints);
    }
    // Points far from unit size (whose squares overflow or underflow) are measured
    // scaled by a power of two, which is exact, and the measure scaled back.
    let largest = points.iter().flat_map(|w| w.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
    if largest.is_finite() && largest > 0.0 && !(2f64.powi(-100)..=2f64.powi(100)).contains(&largest) {
        let s = 2f64.powi((largest.log2().floor() as i32).clamp(-1022, 1023));
        let unit: Vec<Wrench> = points.iter().map(|w| w / s).collect();
        return Ok(times(full_hull_quality(&unit, &config.in_units_of(s))?, s));
    }
    if let Some(u) = null_direction(points, config.rank_tol) {
        let support = points.iter().map(|w| u.dot(w)).fold(f64::NEG_INFINITY, f64::max);
        let minus = points.iter().map(|w| -u.dot(w)).fold(f64::NEG_INFINITY, f64::max);
        let (direction, support) = if support <= minus { (u, support) } else { (-u, minus) };
        // As in `ball_quality`: only a support that confirms it proves the verdict.
        if support <= config.zero_support {
            let scale = magnitude_along(&direction, points);
            return Ok(report(Quality::NotForceClosure(witness(direction, support, scale)), 0, None));
        }
    }
    // Blocks far apart in scale are balanced as in `ball_quality`: the hull is built on
    // `D·w`, a mapped direction `n` is `D n / ‖D n‖` before the map, and the ball is
    // the ellipsoid `D B`.
    let axes = balance(points, config.balance_limit);
    let scale_of = |w: &Wrench| axes.map_or(*w, |a| w.component_mul(&Wrench::from(a)));
    let unmap = |n: &[f64; 6]| match axes {
        None => from_array(n),
        Some(_) => scale_of(&from_array(n)).normalize(),
    };
    let arrays: Vec<[f64; 6]> = points.iter().map(|w| to_array(&scale_of(w))).collect();
    let mut hull = match ConvexHull::<6>::new(&arrays, config.hull) {
        Ok(h) => h,
        Err(e @ HullError::LowerDimensional { affine_dim, dim }) => {
            // Flat affinely to the hull's tolerance: the points lie in a hyperplane
            // u·w = c. When c < 0 (or c > 0, along −u) it misses the origin, which the
            // points' own support along the normal must confirm; a hyperplane through
            // the origin to rounding, with points on both sides, proves nothing.
            let scale = arrays.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            let Some(&normal) = affine_hull(&arrays, config.hull.relative_tolerance * scale).normals().first() else {
                return Err(Error::Thin { missing: dim - affine_dim.min(dim), source: e });
            };
            let u = unmap(&normal);
            let direction = if u.dot(&points[0]) <= 0.0 { u } else { -u };
            let support = points.iter().map(|w| direction.dot(w)).fold(f64::NEG_INFINITY, f64::max);
            if support <= config.zero_support {
                let scale = magnitude_along(&direction, points);
                return Ok(report(Quality::NotForceClosure(witness(direction, support, scale)), 0, None));
            }
            return Err(Error::Thin { missing: dim - affine_dim.min(dim), source: e });
        }
        Err(e) => return Err(Error::Hull(e)),
    };
    // ε is at least the nearest offset less its rounding, and at most the points' own
    // support along that facet's normal (which every point is inside of only to the
    // hull's tolerance).
    let (lower, direction, rounding) = match axes {
        None => {
            let facet = hull.nearest_facet();
            (
                facet.offset - certification_slack(&hull),
                from_array(facet.normal),
                POINT_ROUNDING * hull.largest_coordinate(),
            )
        }
        Some(a) => {
            // A mapped facet `n·x ≤ b` admits the ball of radius `(b − s)/‖D n‖`: the
            // smallest over the facets, in one pass. The support along the unmapped
            // direction `u` rounds by at most `POINT_ROUNDING · Σ|u_i w_i|` per point, which
            // is far below the largest coordinate when `u` lies in the small block.
            hull.set_ellipsoid([0.0; 6], a)?;
            let slack = certification_slack(&hull);
            let width = |n: &[f64; 6]| (0..6).map(|i| (a[i] * n[i]).powi(2)).sum::<f64>().sqrt();
            let lower = hull.facets().map(|f| (f.offset - slack) / width(f.normal)).fold(f64::INFINITY, f64::min);
            let u = unmap(hull.limiting_facet().0.normal);
            (lower, u, POINT_ROUNDING * magnitude_along(&u, points))
        }
    };
    let upper = points.iter().map(|w| direction.dot(w)).fold(f64::NEG_INFINITY, f64::max) / direction.norm() + rounding;
    let q = if lower > config.zero_support {
        Quality::ForceClosure(Bounds { lower, upper })
    } else if upper <= config.zero_support {
        Quality::NotForceClosure(Witness { direction, support: upper })
    } else {
        Quality::Undecided(Bounds { lower: lower.max(0.0), upper })
    };
    Ok(report(q, 0, Some(&hull)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn facet(id: usize, normal: &[f64; 6], offset: f64) -> hull::FacetRef<'_, 6> {
        hull::FacetRef { id, normal, offset, vertices: &[0; 6] }
    }

    fn certified(facets: &[([f64; 6], f64)], t: [f64; 6], slack: f64) -> f64 {
        let refs = facets.iter().enumerate().map(|(id, (n, b))| facet(id, n, *b));
        ray_exit(refs, &t, slack).expect("the ray faces a facet").certified
    }

    /// A facet through the origin, `x₀ ≤ 0`, and one across the ray, `x₁ ≤ 1`.
    fn corner() -> Vec<([f64; 6], f64)> {
        vec![([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0), ([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 1.0)]
    }

    #[test]
    fn a_ray_along_a_facet_through_the_origin_to_rounding_gets_no_positive_bound() {
        let slack = 1e-13;
        // `n·t` is computed as −10⁻²⁰, which may be positive after rounding: the ray may
        // leave at the origin, so nothing above 0 is certified. Leaving out the
        // facets with a computed `n·t ≤ 0` certified (1 − slack)/(1 + r) ≈ 1 here.
        let along = certified(&corner(), [-1e-20, 1.0, 0.0, 0.0, 0.0, 0.0], slack);
        assert_eq!(along, 0.0, "a ray along a facet through the origin certified {along}");
        // Exactly along it, the same: the facet's simplex lies within the slack of the
        // plane the ray runs in, so it may cross the ray anywhere.
        assert_eq!(certified(&corner(), [0.0, 1.0, 0.0, 0.0, 0.0, 0.0], slack), 0.0);
        // A ray clearly away from that facet leaves through the other one at 1.
        let away = certified(&corner(), [-0.5, 1.0, 0.0, 0.0, 0.0, 0.0], slack);
        let r = POINT_ROUNDING;
        assert!(away <= (1.0 - slack) / 1.0 && away >= (1.0 - slack) / (1.0 + r), "{away}");
    }

    #[test]
    fn a_facet_through_the_origin_within_the_slack_may_be_crossed_near_the_origin() {
        // With `n·t = −10⁻⁶` and the facet's offset known to within 10⁻³, the ray may
        // cross it up to s = 10⁻³/10⁻⁶ = 1000 out, beyond the other facet's bound: no
        // bound above 0 is certified.
        let t = [-1e-6, 1.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(certified(&corner(), t, 1e-3), 0.0);
        // Known to within 10⁻¹³, it may be crossed only up to s ≈ 10⁻⁷, so the other
        // facet's bound stands.
        let far = certified(&corner(), t, 1e-13);
        assert!(far > 0.999_999, "{far}");
        // A facet not through the origin (offset above the slack) that the ray runs away
        // from cannot be crossed at all.
        let mut off = corner();
        off[0].1 = 1e-3;
        let beyond = certified(&off, t, 1e-4);
        assert!(beyond > 0.999 && beyond <= 1.0, "{beyond}");
        // A facet a little past the origin (offset −0.9·10⁻³, known to 10⁻³) that the
        // ray runs away from at `n·t = −10⁻³` may be crossed out to
        // (10⁻³ + 0.9·10⁻³)/10⁻³ = 1.9, beyond the other facet's bound: 0.
        let mut past = corner();
        past[0].1 = -0.9e-3;
        assert_eq!(certified(&past, [-1e-3, 1.0, 0.0, 0.0, 0.0, 0.0], 1e-3), 0.0);
        // At `n·t = −10⁻²` only out to 0.19, so the other bound stands.
        let short = certified(&past, [-1e-2, 1.0, 0.0, 0.0, 0.0, 0.0], 1e-3);
        assert!(short > 0.99, "{short}");
    }
}
