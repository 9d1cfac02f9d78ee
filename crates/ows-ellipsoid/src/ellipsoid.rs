//! The OWS-enclosing ellipsoid of §6.4.2 and the quality measured against it.
//!
//! The ellipsoid is a ball in force times an ellipsoid in torque: the product set
//! `{‖f‖ ≤ c} × {(t − t₀)ᵀ W (t − t₀) ≤ 1}` is enclosed by the family
//! `‖f‖²/α + (t − t₀)ᵀ W (t − t₀)/β ≤ 1` with `c²/α + 1/β ≤ 1`, and the member of
//! least volume has `α = 2c²`, `β = 2` (see `docs/ows-ellipsoid.md`).

use crate::{Ellipsoid3, Error, MveeConfig, ObjectWrenchSpace, mvee};
use grasp::{Friction, Grasp, QualityReport, TorqueReference, Wrench};
use hull::{ConvexHull, HullConfig, HullError};
use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3};
use wrench::{GraspWrenchSpace, Mapped, QualityConfig, TaskQuality};

/// The 6-D ellipsoid `{w : ‖L (w − w₀)‖ ≤ 1}` enclosing a sampled OWS (or TWS).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwsEllipsoid {
    force_radius: f64,
    torque: Ellipsoid3,
    reference: TorqueReference,
    map: Matrix6<f64>,
    /// The smallest and largest singular values of `map`: the inverses of the
    /// ellipsoid's longest and shortest semi-axes.
    least_gain: f64,
    most_gain: f64,
}

/// The most the ellipsoid's semi-axes may differ, longest over shortest, for
/// [`ows_quality`], which maps the ellipsoid onto the unit ball and so scales the GWS's
/// force and torque blocks by their inverses: far apart, the support sums lose the
/// short block's digits. Measured on the cube with gravity weighted by c (test
/// `heavy_gravity_scales_the_measure_and_keeps_the_verdict`): the measure met rel. 1e-3
/// at c = 10⁶ (axes about 3·10⁶ apart), stopped up to 0.2 % short of it at 10⁸ and up
/// to 2 % short at 10⁹, stopped undecided at 10¹², and at 10²⁹⁰ "proved" a
/// force-closure grasp not force closure.
pub const MAX_AXIS_RATIO: f64 = 1e10;

impl OwsEllipsoid {
    /// The ellipsoid of §6.4.2 around the samples of `tws`: force radius `c` the largest
    /// sample force (1 N for the OWS, more when gravity is added), the torque ellipsoid
    /// the minimum-volume ellipsoid around the samples' torques.
    ///
    /// `config` defaults to a Khachiyan tolerance of 1e-5 and a floor semi-axis of
    /// 1e-3 times the largest sample torque, for directions with no torque at all
    /// (torques about the axis of a surface of revolution, §6.4.2 and fig. 6.10).
    pub fn new(tws: &ObjectWrenchSpace, config: Option<MveeConfig>) -> Result<Self, Error> {
        let w = tws.wrenches();
        if w.is_empty() {
            return Err(Error::NoSamples);
        }
        let force_radius = w.iter().map(|w| Vector3::new(w[0], w[1], w[2]).norm()).fold(0.0, f64::max);
        let torques: Vec<Vector3<f64>> = w.iter().map(|w| Vector3::new(w[3], w[4], w[5])).collect();
        let max_torque = torques.iter().map(|t| t.norm()).fold(0.0, f64::max);
        let config = config.unwrap_or(MveeConfig {
            tolerance: 1e-5,
            max_iterations: 200_000,
            rank_tolerance: 1e-6,
            floor_semi_axis: if max_torque > 0.0 { 1e-3 * max_torque } else { 1e-3 * force_radius },
        });
        let torque = mvee(&torques, &config)?;
        let (map, least_gain, most_gain) = unit_ball_map(force_radius, &torque);
        Ok(Self { force_radius, torque, reference: *tws.reference(), map, least_gain, most_gain })
    }

    /// The force radius `c`, in N.
    pub fn force_radius(&self) -> f64 {
        self.force_radius
    }

    /// The torque ellipsoid (torques divided by λ, in N).
    pub fn torque_ellipsoid(&self) -> &Ellipsoid3 {
        &self.torque
    }

    /// The reference point and torque length the ellipsoid is expressed in.
    pub fn reference(&self) -> &TorqueReference {
        &self.reference
    }

    /// `‖f‖²/(2c²) + (t − t₀)ᵀ W (t − t₀)/2`: at most 1 inside.
    pub fn level(&self, w: &Wrench) -> f64 {
        let f = Vector3::new(w[0], w[1], w[2]);
        let t = Vector3::new(w[3], w[4], w[5]);
        f.norm_squared() / (2.0 * self.force_radius * self.force_radius) + 0.5 * self.torque.level(&t)
    }

    /// The centre `w₀ = (0, t₀)`.
    pub fn center(&self) -> Wrench {
        let c = self.torque.center;
        Wrench::new(0.0, 0.0, 0.0, c.x, c.y, c.z)
    }

    /// The linear map `L` that sends the ellipsoid, moved to the origin, onto the unit
    /// ball: `blockdiag(I / (√2 c), (W/2)^{1/2})`. Computed once, at construction.
    pub fn map(&self) -> Matrix6<f64> {
        self.map
    }

    /// The tolerances of `config`, which are in N, for the mapped set `L·GWS`: a support
    /// value `h` along a mapped unit direction `v` is the GWS's along `Lᵀv`, which is at
    /// least `σ_min(L)` long, so `zero_support · σ_min(L)` there is at most
    /// `zero_support` N in the grasp's own space; and a gap `Δk` in Q_BF is at most
    /// `Δk / σ_min(L)` N there, so `abs_tol` becomes `abs_tol · σ_min(L)`. Without this,
    /// with gravity weighted 10⁶ times the unit disturbance the bounds stopped 0.4 % apart
    /// reported converged, and with far heavier gravity the mapped wrench space fell
    /// below `zero_support` and force-closure grasps were "proved" not force closure.
    pub fn mapped_config(&self, config: &QualityConfig) -> QualityConfig {
        let s = self.least_gain;
        QualityConfig { zero_support: config.zero_support * s, abs_tol: config.abs_tol * s, ..*config }
    }
}

/// The map `L` and its smallest and largest singular values.
fn unit_ball_map(force_radius: f64, torque: &Ellipsoid3) -> (Matrix6<f64>, f64, f64) {
    let eig = SymmetricEigen::new(torque.shape / 2.0);
    let root: Matrix3<f64> = eig.eigenvectors
        * Matrix3::from_diagonal(&eig.eigenvalues.map(|x| x.max(0.0).sqrt()))
        * eig.eigenvectors.transpose();
    let mut l = Matrix6::zeros();
    let s = 1.0 / (2f64.sqrt() * force_radius);
    for k in 0..3 {
        l[(k, k)] = s;
    }
    l.fixed_view_mut::<3, 3>(3, 3).copy_from(&root);
    let gains = eig.eigenvalues.map(|x| x.max(0.0).sqrt());
    (l, gains.iter().copied().fold(s, f64::min), gains.iter().copied().fold(s, f64::max))
}

/// Q_BF against the OWS ellipsoid (§6.4): the largest `k` with `k · E ⊆ GWS`, computed by
/// mapping the GWS with `L` and measuring the ball centred at `L w₀` (eq. 6.6 with the
/// ellipsoid for the OWS). The grasp's torques are taken about the ellipsoid's reference.
///
/// A witness of no force closure is given in the grasp's own wrench space (torques
/// about the ellipsoid's reference, over its torque length), not in the mapped one.
///
/// A grasp whose lever arms are far out of scale with the ellipsoid's torque length
/// (outside [`wrench::MIN_LEVER_RATIO`]..=[`wrench::MAX_LEVER_RATIO`] of it) is refused
/// with [`wrench::Error::LeverRatio`], as [`wrench::SphereEvaluator`] refuses it.
pub fn ows_quality(
    grasp: &Grasp,
    friction: Friction,
    ellipsoid: &OwsEllipsoid,
    config: &QualityConfig,
) -> Result<QualityReport, Error> {
    let ratio = ellipsoid.most_gain / ellipsoid.least_gain;
    if ratio.is_nan() || ratio > MAX_AXIS_RATIO {
        return Err(Error::AxisRatio { ratio });
    }
    let gws = GraspWrenchSpace::checked(grasp, friction, ellipsoid.reference())?;
    let l = ellipsoid.map();
    let initial: Vec<Wrench> = gws.initial_wrenches().iter().map(|w| l * w).collect();
    let center = l * ellipsoid.center();
    let mapped = Mapped::new(&gws, l);
    let mut report = wrench::ball_quality(&mapped, initial, &center, &ellipsoid.mapped_config(config))?;
    if let grasp::Quality::NotForceClosure(w) = &mut report.quality {
        *w = mapped.unmap_witness(w);
    }
    Ok(report)
}

/// The exact Q_BF over a sampled OWS (eq. 6.6 with the convex hull of the samples as the
/// TWS, fig. 6.9 step 2): the task measure over the vertices of the samples' hull.
///
/// The hull is computed once per object, in [`SampledOws::new`]; when the samples do not
/// span six dimensions (e.g. the torque-free OWS of a sphere about its centre), every
/// sample is a task wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledOws {
    tasks: Vec<Wrench>,
    reference: TorqueReference,
}

impl SampledOws {
    /// The hull vertices of `ows`.
    pub fn new(ows: &ObjectWrenchSpace) -> Result<Self, Error> {
        let points: Vec<[f64; 6]> = ows.wrenches().iter().map(|w| [w[0], w[1], w[2], w[3], w[4], w[5]]).collect();
        let tasks: Vec<Wrench> = match ConvexHull::<6>::new(&points, HullConfig::default()) {
            Ok(h) => {
                let mut used = vec![false; points.len()];
                for f in h.facets() {
                    for &v in f.vertices {
                        used[v as usize] = true;
                    }
                }
                (0..points.len()).filter(|&i| used[i]).map(|i| ows.wrenches()[i]).collect()
            }
            Err(HullError::LowerDimensional { .. }) => {
                ows.wrenches().iter().copied().filter(|w| w.norm() > 0.0).collect()
            }
            Err(e) => return Err(e.into()),
        };
        Ok(Self { tasks, reference: *ows.reference() })
    }

    /// The task wrenches: the hull vertices of the samples.
    pub fn tasks(&self) -> &[Wrench] {
        &self.tasks
    }

    /// The OWS's reference point and torque length, about which the grasp's torques are
    /// taken.
    pub fn reference(&self) -> &TorqueReference {
        &self.reference
    }

    /// Q_BF of `grasp` against the sampled OWS; torques about the OWS's reference. A
    /// grasp out of scale with its torque length is refused as in [`ows_quality`].
    pub fn quality(&self, grasp: &Grasp, friction: Friction, config: &QualityConfig) -> Result<TaskQuality, Error> {
        let gws = GraspWrenchSpace::checked(grasp, friction, &self.reference)?;
        Ok(wrench::task_quality(&gws, gws.initial_wrenches(), &self.tasks, config)?)
    }
}

/// Q_BF against an OWS ellipsoid as a [`grasp::QualityEvaluator`], for the planner's quality
/// stage: [`ows_quality`] with fixed friction and tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwsEvaluator {
    /// The friction coefficient.
    pub friction: Friction,
    /// The ellipsoid (and with it the reference point).
    pub ellipsoid: OwsEllipsoid,
    /// Tolerances and goal of the incremental algorithm.
    pub config: QualityConfig,
}

impl grasp::QualityEvaluator for OwsEvaluator {
    /// A failure of the numerics gives `Undecided` with the trivial bounds `[0, ∞)`.
    fn quality(&self, grasp: &Grasp) -> QualityReport {
        ows_quality(grasp, self.friction, &self.ellipsoid, &self.config).unwrap_or(QualityReport {
            quality: grasp::Quality::Undecided(grasp::Bounds { lower: 0.0, upper: f64::INFINITY }),
            iterations: 0,
            n_vertices: 0,
            n_facets: 0,
        })
    }
}
