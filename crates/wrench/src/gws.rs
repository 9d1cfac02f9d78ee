//! Grasp wrench spaces as support functions: the exact GWS of eq. (6.3) and its
//! linearised counterparts, and the point sets DGWS_Q1 (eq. 6.9) and DGWS_Q2 (eq. 6.10).

use crate::Error;
use crate::cone::{ContactCone, EdgeConvention};
use grasp::{Friction, Grasp, TorqueReference, Witness, Wrench};

/// A convex set in wrench space, known through its support function.
pub trait Support {
    /// The largest `u·w` over the set and a point `w` that attains it (eq. 6.11).
    fn support(&self, u: &Wrench) -> (f64, Wrench);
}

impl<T: Support + ?Sized> Support for &T {
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        (**self).support(u)
    }
}

/// The largest lever ratio `‖c − r‖/λ` that [`GraspWrenchSpace::check_scale`] accepts
/// (dimensionless).
pub const MAX_LEVER_RATIO: f64 = 1e6;
/// The smallest nonzero lever ratio `‖c − r‖/λ` that [`GraspWrenchSpace::check_scale`]
/// accepts (dimensionless).
pub const MIN_LEVER_RATIO: f64 = 1e-6;

/// The widest half angle, in rad (75°), of the cone whose edges start the exact
/// algorithm ([`GraspWrenchSpace::initial_wrenches`]).
pub const MAX_INITIAL_ANGLE: f64 = 75.0 * std::f64::consts::PI / 180.0;

/// The exact grasp wrench space of eq. (6.3): the Minkowski sum of the contacts' cone
/// wrench spaces, each finger pushing with at most 1 N inside its friction cone.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspWrenchSpace {
    cones: Vec<ContactCone>,
}

impl GraspWrenchSpace {
    /// The GWS of `grasp` with one friction coefficient for every contact.
    pub fn new(grasp: &Grasp, friction: Friction, reference: &TorqueReference) -> Self {
        Self { cones: grasp.contacts().iter().map(|c| ContactCone::new(c, friction, reference)).collect() }
    }

    /// [`new`](Self::new), refused with [`Error::LeverRatio`] when the grasp is out of
    /// scale with the torque length ([`check_scale`](Self::check_scale)): what every
    /// measure of a grasp given by a caller starts from.
    pub fn checked(grasp: &Grasp, friction: Friction, reference: &TorqueReference) -> Result<Self, Error> {
        let gws = Self::new(grasp, friction, reference);
        gws.check_scale()?;
        Ok(gws)
    }

    /// The contacts' cones.
    pub fn cones(&self) -> &[ContactCone] {
        &self.cones
    }

    /// Checks that forces and torques/λ can be resolved together: the largest lever
    /// ratio `‖c − r‖/λ` over the contacts must lie in
    /// [[`MIN_LEVER_RATIO`], [`MAX_LEVER_RATIO`]], or be 0 (every contact at `r`, with
    /// torques exactly zero), and a soft finger's `γ/λ` must not exceed
    /// [`MAX_LEVER_RATIO`]. Outside, one block of the wrenches is more than 10⁶ times
    /// the other. The measures build their hulls on balanced coordinates, but beyond
    /// about 10⁷ to 10¹⁰ the support sums themselves lose the small block's digits
    /// (`docs/quality.md`). The sphere, task and OWS measures all check this.
    pub fn check_scale(&self) -> Result<(), Error> {
        let (contact, ratio) = self
            .cones
            .iter()
            // Scaled first, so that a tiny lever arm does not square to zero.
            .map(|c| {
                let (v, m) = (c.lever(), c.lever().amax());
                match m {
                    0.0 => 0.0,
                    m if m.is_finite() => m * (v / m).norm(),
                    _ => f64::INFINITY,
                }
            })
            .enumerate()
            .fold((0, 0.0f64), |best, (i, r)| if r > best.1 { (i, r) } else { best });
        if !(ratio == 0.0 || (MIN_LEVER_RATIO..=MAX_LEVER_RATIO).contains(&ratio)) {
            return Err(Error::LeverRatio { contact, ratio });
        }
        // A soft finger's moment over λ is a lever of its own (a small one is only a
        // small contribution).
        match self.cones.iter().position(|c| c.torsion() > MAX_LEVER_RATIO) {
            Some(contact) => Err(Error::TorsionRatio { contact, ratio: self.cones[contact].torsion() }),
            None => Ok(()),
        }
    }

    /// The union of `m` edge wrenches per contact: points of the GWS (the other fingers
    /// push with zero force).
    pub fn edge_wrenches(&self, m: usize, convention: EdgeConvention) -> Vec<Wrench> {
        self.cones.iter().flat_map(|k| k.edge_wrenches(&k.edges(m, convention))).collect()
    }

    /// The starting points of the exact algorithm (§6.3.3, step 1): the
    /// [`crate::INITIAL_EDGES`] unit-norm edge wrenches per contact, taken on the cone of
    /// half angle `min(atan μ, MAX_INITIAL_ANGLE)` (unit forces inside the friction cone,
    /// so GWS points; the edges themselves for μ up to `tan 75° ≈ 3.7`).
    ///
    /// Edges of a wider cone are nearly tangent to the contact: at μ = 10⁶ their normal
    /// components are 10⁻⁶, each contact's four edges two nearly opposite pairs, and the
    /// starting hull thinner than the hull's tolerance along the normal forces, although
    /// the GWS (half balls) is not thin at all.
    ///
    /// A soft finger's edges take its largest moment about the axis alternately one way
    /// and the other round the ring ([`ContactCone::ring_wrenches`]), four points per
    /// contact as for a point contact: both moments on every edge (eight) started the
    /// benchmark grasps on larger hulls and took 1.6× as long (`docs/benchmarks.md`).
    pub fn initial_wrenches(&self) -> Vec<Wrench> {
        self.cones
            .iter()
            .flat_map(|k| k.ring_wrenches(&k.edges_within(crate::INITIAL_EDGES, MAX_INITIAL_ANGLE)))
            .collect()
    }
}

impl Support for GraspWrenchSpace {
    /// The weakest-wrench step of §6.3.3: by eq. (6.12) the sum of each contact's exact
    /// cone support (fig. 6.8).
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        let mut value = 0.0;
        let mut point = Wrench::zeros();
        for k in &self.cones {
            let s = k.support(u);
            if s.value > 0.0 {
                value += s.value;
                point += k.support_wrench(&s);
            }
        }
        (value, point)
    }
}

/// The linearised GWS of eqs. (6.7)–(6.8), DGWS_Q2: the Minkowski sum over contacts of
/// `conv({0} ∪ {w_i1 … w_im})`, each finger applying a convex combination of its edge
/// forces of total weight at most 1.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizedGws {
    edges: Vec<Vec<Wrench>>,
}

impl LinearizedGws {
    /// The linearised GWS with `m ≥ 3` edges per cone.
    pub fn new(gws: &GraspWrenchSpace, m: usize, convention: EdgeConvention) -> Result<Self, Error> {
        check_edges(m)?;
        Ok(Self { edges: gws.cones.iter().map(|k| k.edge_wrenches(&k.edges(m, convention))).collect() })
    }

    /// Each contact's edge wrenches.
    pub fn edges(&self) -> &[Vec<Wrench>] {
        &self.edges
    }
}

impl Support for LinearizedGws {
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        let mut value = 0.0;
        let mut point = Wrench::zeros();
        for edges in &self.edges {
            let (best, w) = edges
                .iter()
                .map(|w| (u.dot(w), w))
                .fold((0.0, None), |acc, (d, w)| if d > acc.0 { (d, Some(w)) } else { acc });
            if let Some(w) = w {
                value += best;
                point += w;
            }
        }
        (value, point)
    }
}

/// The linearised GWS of the L1 model, `conv({0} ∪ ⋃_i {w_i1 … w_im})`: the fingers'
/// forces sum to at most 1 N (eq. 6.9 with the zero wrench, which changes ε only for
/// grasps that are not force closure, and makes ray shooting from the origin valid).
#[derive(Debug, Clone, PartialEq)]
pub struct UnionGws {
    points: Vec<Wrench>,
}

impl UnionGws {
    /// The L1 set with `m ≥ 3` edges per cone.
    pub fn new(gws: &GraspWrenchSpace, m: usize, convention: EdgeConvention) -> Result<Self, Error> {
        Ok(Self { points: union_points(gws, m, convention)? })
    }
}

impl Support for UnionGws {
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        self.points
            .iter()
            .map(|w| (u.dot(w), *w))
            .fold((0.0, Wrench::zeros()), |acc, x| if x.0 > acc.0 { x } else { acc })
    }
}

/// The image `L·S` of a wrench space under an invertible linear map `L`, e.g. the map
/// that sends an OWS ellipsoid to the unit ball (§6.4): `h_LS(u) = h_S(Lᵀu)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapped<S> {
    inner: S,
    map: nalgebra::Matrix6<f64>,
}

impl<S: Support> Mapped<S> {
    /// `L·inner`.
    pub fn new(inner: S, map: nalgebra::Matrix6<f64>) -> Self {
        Self { inner, map }
    }

    /// The map `L`.
    pub fn map(&self) -> &nalgebra::Matrix6<f64> {
        &self.map
    }

    /// A witness of `L·inner` as one of `inner`: `u·L w ≤ s` over `inner` is
    /// `(Lᵀu)·w ≤ s`, so the direction is `Lᵀu / ‖Lᵀu‖` with support `s / ‖Lᵀu‖`.
    /// (`Lᵀu` is not zero for an invertible `L`; a witness it cannot map, for a map that
    /// is not finite, is returned as it is.)
    pub fn unmap_witness(&self, witness: &Witness) -> Witness {
        let back = self.map.transpose() * witness.direction;
        let length = back.norm();
        if length > 0.0 && length.is_finite() {
            Witness { direction: back / length, support: witness.support / length }
        } else {
            *witness
        }
    }
}

impl<S: Support> Support for Mapped<S> {
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        let (h, w) = self.inner.support(&(self.map.transpose() * u));
        (h, self.map * w)
    }
}

pub(crate) fn check_edges(m: usize) -> Result<(), Error> {
    if (3..=MAX_EDGES).contains(&m) { Ok(()) } else { Err(Error::EdgeCount { edges: m }) }
}

/// The most edges a linearised cone may have: at 64 the median Q2 error is 1.15 % for
/// 4 contacts (`docs/benchmarks.md`), most of the rest being the spherical cap that no
/// edge count recovers, and the hulls of the baselines grow as the cube of the
/// edge count (the full DGWS_Q1 hull of 4 contacts × 256 edges outgrows the default
/// facet budget of 4·10⁶).
pub const MAX_EDGES: usize = 1024;

/// The point set of DGWS_Q1 (eq. 6.9): the union of every contact's `m` edge wrenches.
pub fn union_points(gws: &GraspWrenchSpace, m: usize, convention: EdgeConvention) -> Result<Vec<Wrench>, Error> {
    check_edges(m)?;
    Ok(gws.edge_wrenches(m, convention))
}

/// Largest point set [`minkowski_points`] builds.
pub const MAX_MINKOWSKI_POINTS: usize = 2_000_000;

/// The point set of DGWS_Q2 (eq. 6.10) with the zero force allowed per finger
/// (eq. 6.7): every sum of one element of `{0, w_i1 … w_im}` per contact,
/// `(m + 1)^k` points (`(2m + 1)` per soft finger, whose edges come with either moment).
pub fn minkowski_points(gws: &GraspWrenchSpace, m: usize, convention: EdgeConvention) -> Result<Vec<Wrench>, Error> {
    let lin = LinearizedGws::new(gws, m, convention)?;
    let k = lin.edges.len();
    let count = lin
        .edges
        .iter()
        .try_fold(1u64, |n, e| n.checked_mul(e.len() as u64 + 1))
        .filter(|&c| c <= MAX_MINKOWSKI_POINTS as u64);
    let Some(count) = count else {
        return Err(Error::TooManyPoints { edges: m, contacts: k, limit: MAX_MINKOWSKI_POINTS });
    };
    let mut points = vec![Wrench::zeros()];
    points.reserve(count as usize);
    for edges in &lin.edges {
        let mut next = Vec::with_capacity(points.len() * (edges.len() + 1));
        for p in &points {
            next.push(*p);
            next.extend(edges.iter().map(|w| p + w));
        }
        points = next;
    }
    Ok(points)
}
