//! Convex hulls in `D` dimensions: built by Quickhull, grown one point at a time
//! (beneath–beyond), with outward unit facet normals, offsets and a nearest-facet
//! query, as the incremental quality algorithm of chapter §6.3.3 needs.
//!
//! The hull is triangulated: every facet is a simplex of `D` vertices, so a square face
//! of a cube is two facets with the same hyperplane ([`ConvexHull::distinct_hyperplanes`]
//! merges them).
//! The crate knows nothing about grasps.
//!
//! ```
//! use hull::{ConvexHull, HullConfig};
//! let cube: Vec<[f64; 3]> = (0..8)
//!     .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
//!     .collect();
//! let hull = ConvexHull::<3>::new(&cube, HullConfig::default())?;
//! assert_eq!(hull.n_vertices(), 8);
//! assert_eq!(hull.distinct_hyperplanes(1e-9), 6);
//! assert!(hull.contains(&[0.5, 0.5, 0.5]));
//! # Ok::<(), hull::HullError>(())
//! ```

// Index loops over `D` coordinates read like the linear algebra they implement.
#![allow(clippy::needless_range_loop)]

mod affine;

pub use affine::{AffineHull, affine_hull};

/// The rounding of a dot product of a unit normal with a point in `D` dimensions, per
/// unit of the point's largest coordinate: a generous `8·D·ε` (dimensionless).
fn rounding_per_unit<const D: usize>() -> f64 {
    8.0 * D as f64 * f64::EPSILON
}

/// Default for [`HullConfig::relative_tolerance`].
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-10;

/// Default for [`HullConfig::max_facets`]: 4·10⁶ facets; a 6-D hull that reaches it holds about 1 GB.
/// A 6-D hull of `n` points can have on the order of `n³` facets: the full hull of 1,024
/// linearised cone edges (256 per contact) has about 10⁷.
pub const DEFAULT_MAX_FACETS: usize = 4_000_000;

/// Numerical settings of a hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullConfig {
    /// Distance below which a point counts as lying on a facet's hyperplane, relative to
    /// the largest absolute coordinate of the points the hull was built from
    /// (dimensionless; the absolute tolerance is in the points' own unit).
    ///
    /// A point no further than this outside every facet is inside; a new facet whose
    /// vertices are flatter than a hundredth of it is refused as degenerate.
    ///
    /// Points thinner than about 10⁵ tolerances in some direction need a smaller one:
    /// visibility within the tolerance then tilts facets enough that points end up
    /// outside later facets by more than it (in 6-D slabs, up to 26 tolerances at 10⁴
    /// tolerances thick, 470 at 10³; well within one tolerance at 10⁵ and more). The
    /// hull's offset certificate ([`ConvexHull::offset_slack`]) holds either way.
    pub relative_tolerance: f64,
    /// The most facets the hull may hold; a build or insertion that would need more
    /// stops with [`HullError::TooManyFacets`] instead of taking the machine's memory.
    pub max_facets: usize,
}

impl Default for HullConfig {
    fn default() -> Self {
        Self { relative_tolerance: DEFAULT_RELATIVE_TOLERANCE, max_facets: DEFAULT_MAX_FACETS }
    }
}

/// Why a hull could not be built or grown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HullError {
    /// The hull outgrew its facet budget, [`HullConfig::max_facets`].
    #[error(
        "the hull needs more than {limit} facets (HullConfig::max_facets): give fewer points (a 6-D hull of n points \
         can have about n³ facets), or a larger budget"
    )]
    TooManyFacets { limit: usize },
    /// A coordinate was NaN or infinite.
    #[error("point {index} has a non-finite coordinate {coordinate}: {value}")]
    NonFinite { index: usize, coordinate: usize, value: f64 },
    /// Fewer points than a full-dimensional hull needs.
    #[error("{got} points cannot span {dim} dimensions: at least {need} are needed")]
    TooFewPoints { got: usize, need: usize, dim: usize },
    /// The points lie in a lower-dimensional affine subspace.
    #[error("the points span an affine subspace of dimension {affine_dim}, not {dim}")]
    LowerDimensional { affine_dim: usize, dim: usize },
    /// Adding the point would create a facet flatter than the tolerance allows; the hull
    /// is unchanged.
    #[error("point {index} is too close to the hull's boundary to insert robustly")]
    Degenerate { index: usize },
    /// The tolerance must be positive and finite.
    #[error("relative tolerance must be positive and finite, got {value}")]
    BadTolerance { value: f64 },
    /// A ball or ellipsoid for [`ConvexHull::limiting_facet`] must be finite, with
    /// positive semi-axes, and hold the origin in its interior.
    #[error("the ball to scale is invalid: {what} is {value}")]
    BadBall { what: &'static str, value: f64 },
}

/// Identifies a facet of a hull while it is alive.
pub type FacetId = usize;

/// A borrowed view of one facet.
#[derive(Debug, Clone, Copy)]
pub struct FacetRef<'a, const D: usize> {
    /// The facet's id.
    pub id: FacetId,
    /// The outward unit normal `n`.
    pub normal: &'a [f64; D],
    /// The offset `b` of the hyperplane `n·x = b`; the signed distance of the origin to it
    /// is `−b`, so for a hull around the origin `b` is the origin's distance to the facet.
    pub offset: f64,
    /// Indices of the facet's vertices into [`ConvexHull::points`].
    pub vertices: &'a [u32; D],
}

/// The outcome of [`ConvexHull::add_point`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Insertion {
    /// The point was inside (or within tolerance of) the hull, which is unchanged.
    Inside,
    /// The point is now a vertex; `new_facets` facets were created.
    Added { new_facets: usize },
}

/// Vertex and facet indices inside facets: 32 bits keep a 6-D facet in two cache lines.
type Ix = u32;

/// The hot part of a facet; its outside set, horizon slots and distance to the point
/// being inserted live in parallel vectors. For `D = 6` the first cache line holds what
/// the visibility search reads (the hyperplane and the visit marks), the second the
/// combinatorics.
#[derive(Debug, Clone)]
#[repr(C, align(64))]
struct Facet<const D: usize> {
    normal: [f64; D],
    offset: f64,
    visit: u32,
    alive: bool,
    visible: bool,
    /// A bound on how far the facet's vertices may lie off its hyperplane through
    /// rounding, in the points' unit.
    error: f64,
    vertices: [Ix; D],
    neighbors: [Ix; D],
    /// The signed distance of the point being inserted, for the facets the visibility
    /// search reached (current when `visit` is the insertion's epoch).
    dist: f64,
}

/// A new facet computed before the hull is changed.
#[derive(Debug, Clone)]
struct Pending<const D: usize> {
    normal: [f64; D],
    offset: f64,
    error: f64,
    vertices: [Ix; D],
    neighbors: [Ix; D],
    across: Ix,
    replaced: Ix,
    apex_slot: u8,
}

/// Buffers reused across insertions.
#[derive(Debug, Clone)]
struct Scratch<const D: usize> {
    visible: Vec<Ix>,
    /// The horizon ridges as (visible facet, slot of the invisible neighbour), in the
    /// order the visibility search met them.
    ridges_out: Vec<(Ix, u8)>,
    pending: Vec<Pending<D>>,
    new_ids: Vec<FacetId>,
    orphans: Vec<usize>,
    /// Open-addressing table of the sub-ridges through the new point, for linking.
    ridges: Vec<RidgeSlot>,
    /// The sub-ridges to look up in `ridges`: (key, new facet `<< 8 |` slot).
    keys: Vec<(u64, Ix)>,
}

impl<const D: usize> Default for Scratch<D> {
    fn default() -> Self {
        Self {
            visible: Vec::new(),
            ridges_out: Vec::new(),
            pending: Vec::new(),
            new_ids: Vec::new(),
            orphans: Vec::new(),
            ridges: Vec::new(),
            keys: Vec::new(),
        }
    }
}

/// A sub-ridge of a new facet waiting for the other new facet that shares it: a slot
/// of an open-addressing table, current when `stamp` is the insertion's.
#[derive(Debug, Clone, Copy)]
struct RidgeSlot {
    stamp: u32,
    /// The new facet (its index among the pending ones) shifted by 8 bits, or'ed with
    /// the slot of the vertex the sub-ridge leaves out; `EMPTY_SLOT` once matched.
    pending: Ix,
    /// The sub-ridge's vertices as bits of their local numbers.
    key: u64,
}

const EMPTY_SLOT: Ix = Ix::MAX;

/// A triangulated convex hull of points in `D` dimensions.
#[derive(Debug, Clone)]
pub struct ConvexHull<const D: usize> {
    points: Vec<[f64; D]>,
    facets: Vec<Facet<D>>,
    /// Per facet slot while [`ConvexHull::new`] builds the hull: the points outside it.
    /// Empty afterwards, when points come one at a time.
    outside: Vec<Vec<usize>>,
    building: bool,
    horizon: Vec<[Ix; D]>,
    free: Vec<FacetId>,
    n_alive: usize,
    interior: [f64; D],
    tolerance: f64,
    /// [`HullConfig::max_facets`].
    max_facets: usize,
    /// Per facet slot: the offset, `+∞` for a dead slot (scanned by `nearest_facet`).
    offsets: Vec<f64>,
    /// Per facet slot when a ball or ellipsoid is set: its [`Ball::score`], `+∞` when
    /// dead.
    scores: Vec<f64>,
    ball: Option<Ball<D>>,
    /// A bound on the rounding of one dot product with a point, in the points' unit:
    /// proportional to the largest coordinate of any point given so far.
    rounding: f64,
    /// The largest `error` of any facet written so far, live or dead.
    max_error: f64,
    /// The largest absolute coordinate of any point given so far.
    largest: f64,
    epoch: u32,
    link_epoch: u32,
    /// Per point: the insertion (`link_epoch`) that last numbered it locally, and its
    /// local number then.
    local_stamp: Vec<u32>,
    local_bit: Vec<u8>,
    /// Whether `local_bit` has ever been numbered per insertion; until then it is the
    /// identity.
    numbered_locally: bool,
    scratch: Scratch<D>,
}

/// The set that [`ConvexHull::limiting_facet`] scales: the ellipsoid `c + diag(a)·B` (`B`
/// the unit ball), or the ball `c + B` when the semi-axes `a` are not given.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ball<const D: usize> {
    center: [f64; D],
    axes: Option<[f64; D]>,
}

impl<const D: usize> Ball<D> {
    /// The largest `k` with `k·(c + diag(a)·B)` inside the halfspace `n·x ≤ b`:
    /// `b / (‖diag(a)·n‖ + n·c)`, with `‖n‖` taken as 1 for the ball.
    fn score(&self, normal: &[f64; D], offset: f64) -> f64 {
        let width = match &self.axes {
            None => 1.0,
            Some(a) => (0..D).map(|i| (a[i] * normal[i]).powi(2)).sum::<f64>().sqrt(),
        };
        offset / (width + dot(normal, &self.center))
    }
}

/// Summed in two interleaved halves, which lets the products pair up in SIMD lanes; the
/// rounding bound `8·D·ε` covers any summation order.
fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = [0.0; 2];
    for i in 0..D {
        s[i % 2] += a[i] * b[i];
    }
    s[0] + s[1]
}

pub(crate) fn check_finite<const D: usize>(points: &[[f64; D]]) -> Result<(), HullError> {
    for (index, p) in points.iter().enumerate() {
        if let Some((coordinate, &value)) = p.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(HullError::NonFinite { index, coordinate, value });
        }
    }
    Ok(())
}

impl<const D: usize> ConvexHull<D> {
    /// Builds the hull of `points` by Quickhull.
    ///
    /// Fails with [`HullError::LowerDimensional`] (naming the affine dimension) when the
    /// points do not span `D` dimensions. At most `u32::MAX − 1` points are supported.
    pub fn new(points: &[[f64; D]], config: HullConfig) -> Result<Self, HullError> {
        let rel = config.relative_tolerance;
        if !(rel.is_finite() && rel > 0.0) {
            return Err(HullError::BadTolerance { value: rel });
        }
        check_finite(points)?;
        if points.len() < D + 1 {
            return Err(HullError::TooFewPoints { got: points.len(), need: D + 1, dim: D });
        }
        let scale = points.iter().flat_map(|p| p.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
        let tolerance = rel * scale.max(f64::MIN_POSITIVE);
        let affine = affine_hull(points, tolerance);
        if affine.dim() < D {
            return Err(HullError::LowerDimensional { affine_dim: affine.dim(), dim: D });
        }
        let simplex = affine.spanning_indices().to_vec();
        let mut interior = [0.0; D];
        for &i in &simplex {
            for k in 0..D {
                interior[k] += points[i][k] / (D + 1) as f64;
            }
        }
        let mut hull = Self {
            points: points.to_vec(),
            facets: Vec::with_capacity(8 * D),
            outside: Vec::new(),
            building: true,
            horizon: Vec::new(),
            free: Vec::new(),
            n_alive: 0,
            interior,
            tolerance,
            max_facets: config.max_facets,
            offsets: Vec::with_capacity(8 * D),
            scores: Vec::new(),
            ball: None,
            rounding: rounding_per_unit::<D>() * scale,
            max_error: 0.0,
            largest: scale,
            epoch: 0,
            link_epoch: 0,
            local_stamp: Vec::new(),
            numbered_locally: false,
            local_bit: Vec::new(),
            scratch: Scratch::default(),
        };
        hull.init_simplex(&simplex)?;
        // Assign every other point to the facet it is farthest outside of.
        let all: Vec<FacetId> = (0..hull.facets.len()).collect();
        for q in (0..points.len()).filter(|i| !simplex.contains(i)) {
            hull.assign(q, &all);
        }
        let mut stack: Vec<FacetId> = all;
        while let Some(f) = stack.pop() {
            if !hull.facets[f].alive || hull.outside[f].is_empty() {
                continue;
            }
            let far = *hull.outside[f]
                .iter()
                .max_by(|&&a, &&b| hull.distance(f, a).total_cmp(&hull.distance(f, b)))
                .expect("non-empty");
            match hull.insert(far, f) {
                Ok(()) if hull.n_alive > hull.max_facets => {
                    return Err(HullError::TooManyFacets { limit: hull.max_facets });
                }
                Ok(()) => {}
                Err(HullError::Degenerate { .. }) => {
                    // The farthest point cannot be inserted robustly: it lies within
                    // rounding of the hull; drop it and go on with the rest.
                    hull.outside[f].retain(|&q| q != far);
                    stack.push(f);
                    continue;
                }
                Err(e) => return Err(e),
            };
            let new = std::mem::take(&mut hull.scratch.new_ids);
            let orphans = std::mem::take(&mut hull.scratch.orphans);
            for &q in orphans.iter().filter(|&&q| q != far) {
                hull.assign(q, &new);
            }
            stack.extend(new.iter().copied().filter(|&g| !hull.outside[g].is_empty()));
            hull.scratch.new_ids = new;
            hull.scratch.orphans = orphans;
        }
        hull.outside = Vec::new();
        hull.building = false;
        Ok(hull)
    }

    fn init_simplex(&mut self, simplex: &[usize]) -> Result<(), HullError> {
        // Facet `i` leaves out simplex vertex `i`; its neighbour opposite vertex `j` is
        // facet `j`.
        for i in 0..=D {
            let mut vertices = [0; D];
            let mut neighbors = [0; D];
            let mut slot = 0;
            for j in 0..=D {
                if j != i {
                    vertices[slot] = simplex[j] as Ix;
                    neighbors[slot] = j as Ix;
                    slot += 1;
                }
            }
            let (normal, offset, error) =
                self.hyperplane(&vertices).ok_or(HullError::LowerDimensional { affine_dim: D - 1, dim: D })?;
            self.push_facet(vertices, neighbors, normal, offset, error);
        }
        Ok(())
    }

    fn push_facet(
        &mut self,
        vertices: [Ix; D],
        neighbors: [Ix; D],
        normal: [f64; D],
        offset: f64,
        error: f64,
    ) -> FacetId {
        let id = self.allocate_facet();
        self.write_facet(id, vertices, neighbors, normal, offset, error);
        id
    }

    /// A free facet slot (dead until written), reused or new.
    fn allocate_facet(&mut self) -> FacetId {
        if let Some(id) = self.free.pop() {
            return id;
        }
        self.facets.push(Facet {
            normal: [0.0; D],
            offset: f64::INFINITY,
            vertices: [0; D],
            neighbors: [0; D],
            error: 0.0,
            visit: 0,
            alive: false,
            visible: false,
            dist: 0.0,
        });
        if self.building {
            self.outside.push(Vec::new());
        }
        self.horizon.push([Ix::MAX; D]);
        self.offsets.push(f64::INFINITY);
        if self.ball.is_some() {
            self.scores.push(f64::INFINITY);
        }
        self.facets.len() - 1
    }

    /// Makes slot `id` (from [`allocate_facet`](Self::allocate_facet)) a live facet.
    fn write_facet(
        &mut self,
        id: FacetId,
        vertices: [Ix; D],
        neighbors: [Ix; D],
        normal: [f64; D],
        offset: f64,
        error: f64,
    ) {
        let visit = self.facets[id].visit;
        self.facets[id] =
            Facet { normal, offset, vertices, neighbors, error, visit, alive: true, visible: false, dist: 0.0 };
        if let Some(o) = self.outside.get_mut(id) {
            o.clear();
        }
        self.n_alive += 1;
        self.max_error = self.max_error.max(error);
        self.offsets[id] = offset;
        if let Some(ball) = &self.ball {
            self.scores[id] = ball.score(&normal, offset);
        }
    }

    fn kill_facet(&mut self, f: FacetId) {
        self.facets[f].alive = false;
        self.offsets[f] = f64::INFINITY;
        if self.ball.is_some() {
            self.scores[f] = f64::INFINITY;
        }
        self.n_alive -= 1;
    }

    fn assign(&mut self, q: usize, candidates: &[FacetId]) {
        let mut best = None;
        let mut best_d = self.tolerance;
        for &f in candidates {
            if !self.facets[f].alive {
                continue;
            }
            let d = self.distance(f, q);
            if d > best_d {
                best_d = d;
                best = Some(f);
            }
        }
        if let Some(f) = best {
            self.outside[f].push(q);
        }
    }

    fn distance(&self, f: FacetId, q: usize) -> f64 {
        let facet = &self.facets[f];
        dot(&facet.normal, &self.points[q]) - facet.offset
    }

    /// The outward unit normal and offset of the hyperplane through `vertices`, or
    /// `None` when they are affinely dependent to within the tolerance.
    fn hyperplane(&self, vertices: &[Ix; D]) -> Option<([f64; D], f64, f64)> {
        let base = self.points[vertices[0] as usize];
        let mut m = [[0.0; D]; D];
        for r in 0..D - 1 {
            let p = &self.points[vertices[r + 1] as usize];
            for c in 0..D {
                m[r][c] = p[c] - base[c];
            }
        }
        let mut normal = null_vector(&mut m, 1e-2 * self.tolerance)?;
        let mut offset = dot(&normal, &base);
        if dot(&normal, &self.interior) > offset {
            for x in normal.iter_mut() {
                *x = -*x;
            }
            offset = -offset;
        }
        let error =
            vertices.iter().map(|&v| (dot(&normal, &self.points[v as usize]) - offset).abs()).fold(0.0, f64::max);
        Some((normal, offset, error))
    }

    /// Whether the interior point is inside the hyperplane `n·x = b` by more than the
    /// rounding bound `error` of its vertices and that of the dot product: then no
    /// simplex in the hyperplane's closed outer side, nor any cone over one from a point
    /// beyond it, holds the interior point, which is what keeps it (and with it the
    /// origin, [`Self::offset_slack`]) enclosed an odd number of times.
    fn holds_interior(&self, normal: &[f64; D], offset: f64, error: f64) -> bool {
        dot(normal, &self.interior) < offset - error - 2.0 * self.rounding
    }

    /// Adds point `q` (already in `self.points`) seen from facet `start`. Leaves the new
    /// facets in `self.scratch.new_ids` and the outside points of the removed facets in
    /// `self.scratch.orphans`. The hull is unchanged on error.
    fn insert(&mut self, q: usize, start: FacetId) -> Result<(), HullError> {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            // The marks wrapped: clear them so that no facet looks visited already.
            self.facets.iter_mut().for_each(|f| f.visit = 0);
            self.epoch = 1;
        }
        let epoch = self.epoch;
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.visible.clear();
        scratch.pending.clear();
        scratch.new_ids.clear();
        scratch.orphans.clear();
        let result = self.insert_with(q, start, epoch, &mut scratch);
        self.scratch = scratch;
        result
    }

    fn insert_with(&mut self, q: usize, start: FacetId, epoch: u32, s: &mut Scratch<D>) -> Result<(), HullError> {
        let qi = q as Ix;
        let point = self.points[q];
        let tol = self.tolerance;
        {
            let f0 = &mut self.facets[start];
            f0.dist = dot(&f0.normal, &point) - f0.offset;
            f0.visit = epoch;
            f0.visible = true;
        }
        // Breadth first over the visible facets. A neighbour seen before is measured again
        // (to the same value) rather than branched around, and is queued only when new
        // and visible: `s.visible` is written ahead of its logical length `n`.
        // The ridges to invisible neighbours (the horizon) are listed the same way.
        s.visible.push(start as Ix);
        let (mut i, mut n, mut nh) = (0, 1, 0);
        while i < n {
            let f = s.visible[i] as usize;
            i += 1;
            if s.visible.len() < n + D {
                s.visible.resize(2 * (n + D), 0);
            }
            if s.ridges_out.len() < nh + D {
                s.ridges_out.resize(2 * (nh + D), (0, 0));
            }
            let neighbors = self.facets[f].neighbors;
            for (slot, g) in neighbors.into_iter().enumerate() {
                let facet = &mut self.facets[g as usize];
                let fresh = facet.visit != epoch;
                let d = dot(&facet.normal, &point) - facet.offset;
                let visible = d > tol;
                facet.visit = epoch;
                facet.dist = d;
                facet.visible = visible;
                s.visible[n] = g;
                n += (fresh & visible) as usize;
                s.ridges_out[nh] = (f as Ix, slot as u8);
                nh += (!visible) as usize;
            }
        }
        s.visible.truncate(n);
        s.ridges_out.truncate(nh);
        // The start was measured again too; it is beyond the tolerance by the callers'
        // choice, so it stayed visible.
        debug_assert!(self.facets[start].visible);
        // New facets: one per horizon ridge, computed before anything changes. The new
        // hyperplane is in the pencil of the two facets at the ridge. Its rounding error
        // on the vertices is bounded from theirs; where the bound is not small enough it
        // is measured, and where rounding shows the hyperplane is recomputed from them.
        let check = 1e-2 * tol;
        let rounding = self.rounding;
        for &(f, slot) in &s.ridges_out {
            let (f, slot) = (f as usize, slot as usize);
            let fa = &self.facets[f];
            let g = fa.neighbors[slot];
            let ga = &self.facets[g as usize];
            let mut vertices = fa.vertices;
            vertices[slot] = qi;
            let (df, dg) = (fa.dist, ga.dist);
            let mut normal = [0.0; D];
            for k in 0..D {
                normal[k] = df * ga.normal[k] - dg * fa.normal[k];
            }
            let mut offset = df * ga.offset - dg * fa.offset;
            let norm = dot(&normal, &normal).sqrt();
            let mut error = f64::INFINITY;
            if norm.is_finite() && norm > 0.0 {
                let inv = 1.0 / norm;
                for x in normal.iter_mut() {
                    *x *= inv;
                }
                offset *= inv;
                let (af, ag) = (df.abs(), dg.abs());
                error = (af * ga.error + ag * fa.error + (af + ag) * rounding) * inv;
                if error > check {
                    error = vertices
                        .iter()
                        .map(|&v| (dot(&normal, &self.points[v as usize]) - offset).abs())
                        .fold(0.0, f64::max)
                        + rounding;
                }
                if !self.holds_interior(&normal, offset, error) {
                    error = f64::INFINITY;
                }
            }
            if error.is_nan() || error > check {
                (normal, offset, error) = self.hyperplane(&vertices).ok_or(HullError::Degenerate { index: q })?;
                if !self.holds_interior(&normal, offset, error) {
                    return Err(HullError::Degenerate { index: q });
                }
            }
            self.horizon[f][slot] = s.pending.len() as Ix;
            s.pending.push(Pending {
                vertices,
                across: g,
                replaced: f as Ix,
                apex_slot: slot as u8,
                normal,
                offset,
                error,
                neighbors: [Ix::MAX; D],
            });
        }
        self.link_pending(q, s)?;
        // Commit: kill the visible facets, then create the new ones.
        for &f in &s.visible {
            let f = f as usize;
            self.kill_facet(f);
            if let Some(o) = self.outside.get_mut(f) {
                s.orphans.append(o);
            }
        }
        // Slots for the new facets first, so that each is written once and whole.
        for _ in 0..s.pending.len() {
            let id = self.allocate_facet();
            s.new_ids.push(id);
        }
        self.free.extend(s.visible.iter().map(|&f| f as usize));
        for (p, &id) in s.pending.iter().zip(&s.new_ids) {
            // Map every slot through the new ids (the apex slot through id 0, without a
            // branch), then put the old facet across the horizon ridge in the apex slot.
            let mut neighbors = [0; D];
            for (n, &k) in neighbors.iter_mut().zip(&p.neighbors) {
                *n = s.new_ids[(k as usize) * (k != Ix::MAX) as usize] as Ix;
            }
            neighbors[p.apex_slot as usize] = p.across;
            self.write_facet(id, p.vertices, neighbors, p.normal, p.offset, p.error);
            // The old facet's slot that pointed at the replaced one now points here
            // (selected with masks: a search would branch unpredictably).
            let across = &mut self.facets[p.across as usize];
            let mut hits = 0;
            for n in across.neighbors.iter_mut() {
                let hit = (*n == p.replaced) as Ix;
                *n = (*n & hit.wrapping_sub(1)) | (id as Ix & hit.wrapping_neg());
                hits += hit;
            }
            if hits > 1 {
                // Twins: the old facet has the replaced one's vertices and is linked to it
                // on more than one ridge. Only the slot across this ridge (its vertex is not
                // in the new facet) is this new facet's; the others wait for theirs.
                for k in 0..D {
                    if across.neighbors[k] == id as Ix && p.vertices.contains(&across.vertices[k]) {
                        across.neighbors[k] = p.replaced;
                    }
                }
            }
        }
        Ok(())
    }

    /// Links the new facets along their shared sub-ridges: the faces through the new
    /// point `q` that two of them share. A sub-ridge not shared by exactly two new facets
    /// means the insertion is not robust.
    fn link_pending(&mut self, q: usize, s: &mut Scratch<D>) -> Result<(), HullError> {
        match self.link_by_masks(q, s) {
            Ok(true) => Ok(()),
            // Too many horizon vertices for the masks, or a sub-ridge that does not pair
            // up (a visible region that rounding left not quite a disc): the walk links
            // each shared face through the old facets' adjacency instead.
            Ok(false) | Err(HullError::Degenerate { .. }) => {
                for p in &mut s.pending {
                    p.neighbors = [Ix::MAX; D];
                }
                self.link_by_walk(q, s)
            }
            Err(e) => Err(e),
        }
    }

    /// Numbers the vertices of the new facets `0, 1, …` in `local_bit` for the insertion
    /// `stamp`; `false` when there are more than 64. The apex gets a number too (its bit
    /// is left out of every key).
    fn number_locally(&mut self, s: &Scratch<D>, stamp: u32) -> bool {
        self.numbered_locally = true;
        if self.local_stamp.len() < self.points.len() {
            self.local_stamp.resize(self.points.len(), 0);
            self.local_bit.resize(self.points.len(), 0);
        }
        // Without branching on whether each vertex is new; the count is checked after.
        let mut n_local = 0u32;
        for p in &s.pending {
            for &v in &p.vertices {
                let v = v as usize;
                let fresh = (self.local_stamp[v] != stamp) as u32;
                let old = self.local_bit[v] as u32;
                self.local_bit[v] = (fresh * n_local.min(255) + (1 - fresh) * old) as u8;
                self.local_stamp[v] = stamp;
                n_local += fresh;
            }
        }
        n_local <= 64
    }

    /// Links through a hash table of sub-ridges written as bit masks over the horizon's
    /// vertices (a vertex's bit is its index while the hull has at most 64 points, else
    /// its number for this insertion), so that keys compare exactly. Shortcut links (two
    /// horizon ridges of one old facet) bypass the table. Returns `false`, having
    /// linked nothing, when the horizon has more than 64 vertices, and
    /// [`HullError::Degenerate`] when a sub-ridge does not pair up.
    fn link_by_masks(&mut self, q: usize, s: &mut Scratch<D>) -> Result<bool, HullError> {
        let n_pending = s.pending.len();
        if n_pending >= 1 << 24 {
            // A table slot keeps the new facet's index in 24 bits.
            return Ok(false);
        }
        self.link_epoch = self.link_epoch.wrapping_add(1);
        if self.link_epoch == 0 {
            // The stamps wrapped: clear them so that nothing stale looks current.
            self.local_stamp.iter_mut().for_each(|x| *x = 0);
            s.ridges.iter_mut().for_each(|r| r.stamp = 0);
            self.link_epoch = 1;
        }
        let stamp = self.link_epoch;
        let n_points = self.points.len();
        if n_points <= 64 && !self.numbered_locally {
            // Few enough points to number them all once: a vertex's bit is its index
            // (until local numbering first overwrites it; a failed insertion can bring
            // the count back to 64).
            while self.local_bit.len() < n_points {
                self.local_bit.push(self.local_bit.len() as u8);
            }
        } else if !self.number_locally(s, stamp) {
            return Ok(false);
        }
        // Slots linked so far: every new facet has `D − 1` sub-ridges through the apex.
        let mut linked = 0usize;
        // First the shortcuts, without branching: when the replaced facet's ridge
        // opposite vertex j is on the horizon too, its new facet is the partner (which
        // finds this one the same way). The other sub-ridges are listed for the table.
        let most = n_pending * (D - 1);
        if s.keys.len() < most {
            s.keys.resize(most, (0, 0));
        }
        let mut n_keys = 0;
        for idx in 0..n_pending {
            let p = &mut s.pending[idx];
            let apex = p.apex_slot as usize;
            let bits: [u64; D] = std::array::from_fn(|j| 1u64 << self.local_bit[p.vertices[j] as usize]);
            let full = bits.iter().fold(0u64, |m, b| m | b) & !bits[apex];
            let f = p.replaced as usize;
            for jj in 0..D - 1 {
                // Every slot but the apex's, without a branch.
                let j = jj + (jj >= apex) as usize;
                let g = self.facets[f].neighbors[j] as usize;
                // 1 when the neighbour is visible (no shortcut), else 0; integer arithmetic
                // keeps the compiler from branching on it.
                let hashed = self.facets[g].visible as Ix;
                // The partner, or `Ix::MAX` (all ones) when not a shortcut.
                p.neighbors[j] = self.horizon[f][j] | hashed.wrapping_neg();
                linked += (1 - hashed) as usize;
                s.keys[n_keys] = (full & !bits[j], ((idx as Ix) << 8) | j as Ix);
                n_keys += hashed as usize;
            }
        }
        // Then the table: each listed sub-ridge is met twice, once to enter it and once
        // to match it. A load of at most 1/2; a slot is current when its stamp is this
        // insertion's.
        let want = (2 * n_keys).next_power_of_two().max(16);
        if s.ridges.len() < want {
            s.ridges.resize(want, RidgeSlot { stamp: 0, key: 0, pending: EMPTY_SLOT });
        }
        let mask = want - 1;
        for &(key, here) in &s.keys[..n_keys] {
            let (idx, j) = ((here >> 8) as usize, (here & 0xff) as usize);
            let mut at = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40) as usize & mask;
            loop {
                let r = &mut s.ridges[at];
                if r.stamp != stamp {
                    *r = RidgeSlot { stamp, key, pending: here };
                    break;
                }
                if r.key == key {
                    if r.pending == EMPTY_SLOT {
                        // A third new facet on one sub-ridge.
                        return Err(HullError::Degenerate { index: q });
                    }
                    let (other, other_slot) = ((r.pending >> 8) as usize, (r.pending & 0xff) as usize);
                    r.pending = EMPTY_SLOT;
                    s.pending[other].neighbors[other_slot] = idx as Ix;
                    s.pending[idx].neighbors[j] = other as Ix;
                    linked += 2;
                    break;
                }
                at = (at + 1) & mask;
            }
        }
        // Each slot is filled once (a shortcut fills its own, a match both), so the count
        // tells whether all are.
        if linked == most {
            debug_assert!(
                s.pending.iter().all(|p| (0..D).all(|j| j == p.apex_slot as usize || p.neighbors[j] != Ix::MAX))
            );
            Ok(true)
        } else {
            Err(HullError::Degenerate { index: q })
        }
    }

    /// Links by walking around the (D−2)-face that two new facets share, through visible
    /// facets, to the next horizon ridge.
    fn link_by_walk(&mut self, q: usize, s: &mut Scratch<D>) -> Result<(), HullError> {
        let bound = s.visible.len() + 2;
        let n_pending = s.pending.len();
        for idx in 0..n_pending {
            let (f, apex) = (s.pending[idx].replaced as usize, s.pending[idx].apex_slot as usize);
            for j in 0..D {
                if j == apex || s.pending[idx].neighbors[j] != Ix::MAX {
                    continue;
                }
                let fv = &self.facets[f].vertices;
                let (mut cur, mut x, mut y) = (f, fv[j], fv[apex]);
                let mut steps = 0;
                let (other, other_slot) = loop {
                    steps += 1;
                    let c = &self.facets[cur];
                    let sx = c.vertices.iter().position(|&v| v == x);
                    let (Some(sx), true) = (sx, steps <= bound) else {
                        return Err(HullError::Degenerate { index: q });
                    };
                    let next = c.neighbors[sx] as usize;
                    let nf = &self.facets[next];
                    if !(nf.visit == self.epoch && nf.visible) {
                        let Some(sy) = c.vertices.iter().position(|&v| v == y) else {
                            return Err(HullError::Degenerate { index: q });
                        };
                        break (self.horizon[cur][sx] as usize, sy);
                    }
                    // The slot of `next` across the ridge `cur ∖ {x}`: its one vertex not in
                    // that ridge, which is `x` itself when the two facets have the same
                    // vertices (a ridge of four facets can leave such twins).
                    let across = |k: usize| {
                        let v = nf.vertices[k];
                        nf.neighbors[k] as usize == cur && (v == x || !c.vertices.contains(&v))
                    };
                    let Some(k) = (0..D).find(|&k| across(k)) else {
                        return Err(HullError::Degenerate { index: q });
                    };
                    (x, y) = (y, nf.vertices[k]);
                    cur = next;
                };
                if other >= n_pending {
                    return Err(HullError::Degenerate { index: q });
                }
                s.pending[idx].neighbors[j] = other as Ix;
                s.pending[other].neighbors[other_slot] = idx as Ix;
            }
        }
        Ok(())
    }

    /// Adds one point. A point inside the hull (to within the tolerance) leaves it
    /// unchanged; one that cannot be inserted robustly gives [`HullError::Degenerate`]
    /// and also leaves it unchanged.
    pub fn add_point(&mut self, point: [f64; D]) -> Result<Insertion, HullError> {
        self.add_point_near(point, None)
    }

    /// [`add_point`](Self::add_point) for a point thought to lie beyond facet `hint`,
    /// which saves the scan for a visible facet when it does.
    pub fn add_point_near(&mut self, point: [f64; D], hint: Option<FacetId>) -> Result<Insertion, HullError> {
        let index = self.points.len();
        check_finite(std::slice::from_ref(&point)).map_err(|e| match e {
            HullError::NonFinite { coordinate, value, .. } => HullError::NonFinite { index, coordinate, value },
            other => other,
        })?;
        let beyond = |f: &Facet<D>| dot(&f.normal, &point) - f.offset;
        let hinted =
            hint.filter(|&h| h < self.facets.len() && self.facets[h].alive && beyond(&self.facets[h]) > self.tolerance);
        let start = hinted.or_else(|| {
            let mut best = None;
            let mut best_d = self.tolerance;
            for (id, f) in self.facets.iter().enumerate() {
                if f.alive {
                    let d = beyond(f);
                    if d > best_d {
                        best_d = d;
                        best = Some(id);
                    }
                }
            }
            best
        });
        let Some(start) = start else {
            return Ok(Insertion::Inside);
        };
        if self.n_alive >= self.max_facets {
            return Err(HullError::TooManyFacets { limit: self.max_facets });
        }
        let largest = point.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        self.largest = self.largest.max(largest);
        self.rounding = rounding_per_unit::<D>() * self.largest;
        self.points.push(point);
        match self.insert(index, start) {
            Ok(()) => Ok(Insertion::Added { new_facets: self.scratch.new_ids.len() }),
            Err(e) => {
                self.points.pop();
                Err(e)
            }
        }
    }

    /// All points given to the hull, vertices or not, in the order given.
    pub fn points(&self) -> &[[f64; D]] {
        &self.points
    }

    /// The absolute tolerance in the points' unit.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest absolute coordinate of any point given so far, in the points' unit.
    pub fn largest_coordinate(&self) -> f64 {
        self.largest
    }

    /// A bound, in the points' unit, on how far the offset `b` of any live facet may
    /// exceed `min_v n·v / ‖n‖` over the facet's vertices `v` in exact arithmetic: the
    /// rounding of the facets' hyperplanes and of their normals' unit length.
    ///
    /// Every point `x` of a facet's simplex is a convex combination of its vertices, so
    /// `n·x ≥ b − offset_slack()` and, by Cauchy–Schwarz, `‖x‖ ≥ b − offset_slack()`
    /// (for `b` above the slack). When `r = nearest_facet().offset − offset_slack()` is
    /// positive, every ray from the origin meets some facet's simplex, so no nearer than
    /// `r`: a lower bound on the radius of the largest ball about the origin in the
    /// convex hull of the points, with rounding accounted for.
    ///
    /// That every ray meets a facet does not need the surface to be convex or a
    /// manifold, which rounding cannot promise on very thin inputs
    /// ([`Self::non_manifold_ridges`]). It needs three invariants, which
    /// [`Self::validate`] checks: the links pair up the facets on each ridge, so the
    /// facets form a surface closed mod 2 (an insertion replaces the visible facets `V`
    /// by the cones over the ridges where a link leaves `V`, which adds the boundary of
    /// the cone over `V` from the new point); every facet has the interior point inside
    /// by more than its rounding bound, so no such cone ever holds it and it stays
    /// enclosed an odd number of times, as by the first simplex; and `r > 0` puts the
    /// origin inside every facet's hyperplane by more than that bound too, so the segment
    /// from the interior point to the origin meets no facet and the origin is enclosed
    /// an odd number of times as well. A ray from it therefore crosses the surface. (The
    /// test `the_interior_point_and_the_origin_are_enclosed_an_odd_number_of_times`
    /// counts those enclosures as ray crossings on slabs with ridges in four facets.)
    pub fn offset_slack(&self) -> f64 {
        // `error` bounds |n·v − b| over a facet's vertices (measured ones without the
        // rounding of the measurement, hence one `rounding`); the other covers `‖n‖ ≠ 1`:
        // a unit normal to rounding changes `b ≤ √D · max|x|` by about `D·ε` of it,
        // well below `8·D·ε · max|x|`.
        self.max_error + 2.0 * self.rounding
    }

    /// The alive facets.
    pub fn facets(&self) -> impl Iterator<Item = FacetRef<'_, D>> {
        self.facets.iter().enumerate().filter(|(_, f)| f.alive).map(|(id, f)| FacetRef {
            id,
            normal: &f.normal,
            offset: f.offset,
            vertices: &f.vertices,
        })
    }

    /// The facets the last successful [`add_point`](Self::add_point) created.
    pub fn last_new_facets(&self) -> &[FacetId] {
        &self.scratch.new_ids
    }

    /// Facet `id`, if it is alive. An id can be reused once its facet has died: compare
    /// the normal to tell a facet from its successor.
    pub fn facet(&self, id: FacetId) -> Option<FacetRef<'_, D>> {
        let f = self.facets.get(id).filter(|f| f.alive)?;
        Some(FacetRef { id, normal: &f.normal, offset: f.offset, vertices: &f.vertices })
    }

    /// The facet with the smallest offset: for a hull that contains the origin, the facet
    /// nearest to it. A scan over a dense array of offsets.
    pub fn nearest_facet(&self) -> FacetRef<'_, D> {
        self.facet_ref(argmin(&self.offsets))
    }

    /// Sets the centre `c` (`‖c‖ < 1`) of the unit ball that
    /// [`limiting_facet`](Self::limiting_facet) scales; facets created from now on keep
    /// their score `b / (1 + n·c)` up to date, existing ones are rescored now. A centre
    /// that is not finite or not inside the unit ball is refused with
    /// [`HullError::BadBall`], and the hull is left as it was.
    pub fn set_ball_center(&mut self, center: [f64; D]) -> Result<(), HullError> {
        self.set_ball(Ball { center, axes: None })
    }

    /// Sets the axis-aligned ellipsoid `c + diag(a)·B` (`B` the unit ball, semi-axes
    /// `a > 0`, the origin inside: `‖c / a‖ < 1`, dividing componentwise) that
    /// [`limiting_facet`](Self::limiting_facet) scales: a facet `n·x ≤ b` then scores
    /// `b / (‖diag(a)·n‖ + n·c)`. This is the ball measure of a set mapped by
    /// `diag(a)`, scored in the mapped set's own coordinates. Values that break those
    /// conditions are refused with [`HullError::BadBall`], and the hull is left as it
    /// was.
    pub fn set_ellipsoid(&mut self, center: [f64; D], axes: [f64; D]) -> Result<(), HullError> {
        self.set_ball(Ball { center, axes: Some(axes) })
    }

    fn set_ball(&mut self, ball: Ball<D>) -> Result<(), HullError> {
        let bad = |what, value| Err(HullError::BadBall { what, value });
        if let Some(&value) = ball.center.iter().find(|x| !x.is_finite()) {
            return bad("a coordinate of the centre", value);
        }
        let axes = ball.axes.unwrap_or([1.0; D]);
        if let Some(&value) = axes.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
            return bad("a semi-axis", value);
        }
        // `‖c / a‖ < 1`: the origin inside, so that every score's denominator is positive.
        let reach = (0..D).map(|i| (ball.center[i] / axes[i]).powi(2)).sum::<f64>().sqrt();
        if reach >= 1.0 {
            return bad("the centre's distance in semi-axes (it must be below 1)", reach);
        }
        self.ball = Some(ball);
        self.scores =
            self.facets.iter().map(|f| if f.alive { ball.score(&f.normal, f.offset) } else { f64::INFINITY }).collect();
        Ok(())
    }

    /// For the ball centre `c` set by [`set_ball_center`](Self::set_ball_center) (the
    /// origin when none is set), the facet `n·x ≤ b` with the smallest `b / (1 + n·c)`
    /// and that value: the largest `k` with `k · (c + B)` inside the hull, `B` the unit
    /// ball, for a hull that contains the origin. For an ellipsoid set by
    /// [`set_ellipsoid`](Self::set_ellipsoid), the same with its score.
    pub fn limiting_facet(&self) -> (FacetRef<'_, D>, f64) {
        match self.ball {
            None => {
                let f = self.nearest_facet();
                let b = f.offset;
                (f, b)
            }
            Some(_) => {
                let id = argmin(&self.scores);
                (self.facet_ref(id), self.scores[id])
            }
        }
    }

    fn facet_ref(&self, id: FacetId) -> FacetRef<'_, D> {
        let f = &self.facets[id];
        FacetRef { id, normal: &f.normal, offset: f.offset, vertices: &f.vertices }
    }

    /// The number of (simplicial) facets.
    pub fn n_facets(&self) -> usize {
        self.n_alive
    }

    /// The number of points that are vertices of some facet.
    pub fn n_vertices(&self) -> usize {
        let mut used = vec![false; self.points.len()];
        for f in self.facets.iter().filter(|f| f.alive) {
            for &v in &f.vertices {
                used[v as usize] = true;
            }
        }
        used.iter().filter(|&&u| u).count()
    }

    /// How far `point` is outside the hull's farthest facet plane (negative inside).
    pub fn max_violation(&self, point: &[f64; D]) -> f64 {
        self.facets().map(|f| dot(f.normal, point) - f.offset).fold(f64::NEG_INFINITY, f64::max)
    }

    /// True when `point` is inside or within the tolerance of the hull.
    pub fn contains(&self, point: &[f64; D]) -> bool {
        self.max_violation(point) <= self.tolerance
    }

    /// The number of distinct facet hyperplanes: the facets of the polytope, with the
    /// triangulation's coplanar simplices merged when their normals agree to within
    /// `angle_tolerance` (rad) and their offsets to within the hull tolerance.
    pub fn distinct_hyperplanes(&self, angle_tolerance: f64) -> usize {
        let ids: Vec<FacetId> = self.facets().map(|f| f.id).collect();
        let mut parent: Vec<usize> = (0..self.facets.len()).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        // The chord between unit normals is the angle to first order, and unlike the
        // cosine it does not round to 1 for tiny angles.
        let chord = |a: &[f64; D], b: &[f64; D]| (0..D).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
        for &f in &ids {
            for g in self.facets[f].neighbors.map(|g| g as usize) {
                let (a, b) = (&self.facets[f], &self.facets[g]);
                if chord(&a.normal, &b.normal) <= angle_tolerance
                    && (a.offset - b.offset).abs() <= self.tolerance.max(1e-12)
                {
                    let (rf, rg) = (find(&mut parent, f), find(&mut parent, g));
                    parent[rf] = rg;
                }
            }
        }
        let mut roots: Vec<usize> = ids.iter().map(|&f| find(&mut parent, f)).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }

    /// The number of ridges that lie in more than two facets. Zero for a hull of points
    /// in general position; inputs far thinner than they are wide (below about 10⁻⁷ of
    /// their width in 6-D, at the default tolerance) can have some, paired up by the links so that the surface
    /// stays closed mod 2 and [`Self::offset_slack`] stays a certificate. A scan of all
    /// ridges, for tests and diagnostics.
    pub fn non_manifold_ridges(&self) -> usize {
        let mut ridges: std::collections::HashMap<[Ix; D], u32> = std::collections::HashMap::new();
        for f in self.facets() {
            for skip in 0..D {
                let mut ridge = *f.vertices;
                ridge[skip] = Ix::MAX;
                ridge.sort_unstable();
                *ridges.entry(ridge).or_default() += 1;
            }
        }
        ridges.values().filter(|&&n| n > 2).count()
    }

    /// Checks the hull's invariants, which [`Self::offset_slack`]'s certificate rests on:
    /// every link from a facet across one of its ridges reaches a live facet on that
    /// ridge whose slot across it links back (so the links pair up the facets on each
    /// ridge and the surface is closed mod 2), every alive facet has the interior point
    /// inside by more than its rounding bound, its normal is a unit vector and its
    /// vertices lie on its hyperplane within that bound, and (when `points` is true)
    /// every point is inside or on every facet. Returns a description of the first
    /// violation.
    ///
    /// A ridge may lie in four or more facets (paired up) on inputs so thin that rounding
    /// decides visibility; [`Self::non_manifold_ridges`] counts those.
    pub fn validate(&self, points: bool) -> Result<(), String> {
        for f in self.facets() {
            let facet = &self.facets[f.id];
            let length = dot(f.normal, f.normal).sqrt();
            if (length - 1.0).abs() > 4.0 * D as f64 * f64::EPSILON {
                return Err(format!("facet {} has a normal of length {length}", f.id));
            }
            // A measured distance is off the exact one by at most `rounding`.
            let off = facet
                .vertices
                .iter()
                .map(|&v| (dot(f.normal, &self.points[v as usize]) - f.offset).abs())
                .fold(0.0, f64::max);
            if !(off <= facet.error + self.rounding && facet.error <= self.max_error) {
                return Err(format!(
                    "facet {}: vertices {off:e} off its hyperplane, its bound {:e}, the hull's {:e}",
                    f.id, facet.error, self.max_error
                ));
            }
            for (slot, g) in facet.neighbors.map(|g| g as usize).into_iter().enumerate() {
                let other = &self.facets[g];
                if !other.alive {
                    return Err(format!("facet {} links dead facet {g}", f.id));
                }
                let x = facet.vertices[slot];
                let in_ridge = |v: &Ix| *v != x && facet.vertices.contains(v);
                if other.vertices.iter().filter(|v| in_ridge(v)).count() != D - 1 {
                    return Err(format!("facets {} and {g} do not share the ridge of slot {slot}", f.id));
                }
                let back = other.vertices.iter().position(|v| !in_ridge(v)).expect("one vertex is off the ridge");
                if other.neighbors[back] as usize != f.id {
                    return Err(format!("facet {} -> {g} across slot {slot} is not mutual", f.id));
                }
            }
            if dot(f.normal, &self.interior) - f.offset >= -(facet.error + self.rounding) {
                return Err(format!("facet {} does not have the interior point inside", f.id));
            }
            if points {
                for (i, p) in self.points.iter().enumerate() {
                    let d = dot(f.normal, p) - f.offset;
                    if d > self.tolerance {
                        return Err(format!("point {i} is {d:e} outside facet {}", f.id));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The index of the smallest value (the first of equal ones); `values` is not empty and
/// holds no NaN.
fn argmin(values: &[f64]) -> usize {
    // Four running minima per chunk let the comparisons pipeline; the index is found
    // in a second pass.
    let mut m = [f64::INFINITY; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for k in 0..4 {
            if c[k] < m[k] {
                m[k] = c[k];
            }
        }
    }
    let mut min = m[0].min(m[1]).min(m[2].min(m[3]));
    for &x in chunks.remainder() {
        min = min.min(x);
    }
    values.iter().position(|&x| x == min).unwrap_or(0)
}

/// A unit null vector of the first `D − 1` rows of `m`, by Gaussian elimination with
/// full pivoting; `None` when a pivot is at most `min_pivot`.
fn null_vector<const D: usize>(m: &mut [[f64; D]; D], min_pivot: f64) -> Option<[f64; D]> {
    let rows = D - 1;
    let mut cols: [usize; D] = std::array::from_fn(|i| i);
    for r in 0..rows {
        let (mut pr, mut pc, mut best) = (r, r, 0.0);
        for (i, row) in m.iter().enumerate().take(rows).skip(r) {
            for (j, &x) in row.iter().enumerate().skip(r) {
                if x.abs() > best {
                    best = x.abs();
                    pr = i;
                    pc = j;
                }
            }
        }
        if best.is_nan() || best <= min_pivot {
            return None;
        }
        m.swap(r, pr);
        if pc != r {
            for row in m.iter_mut() {
                row.swap(r, pc);
            }
            cols.swap(r, pc);
        }
        let pivot = m[r][r];
        for i in r + 1..rows {
            let factor = m[i][r] / pivot;
            if factor != 0.0 {
                for j in r..D {
                    m[i][j] -= factor * m[r][j];
                }
            }
        }
    }
    let mut x = [0.0; D];
    x[D - 1] = 1.0;
    for r in (0..rows).rev() {
        let mut s = m[r][D - 1];
        for j in r + 1..rows {
            s += m[r][j] * x[j];
        }
        x[r] = -s / m[r][r];
    }
    let norm = dot(&x, &x).sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let mut normal = [0.0; D];
    for j in 0..D {
        normal[cols[j]] = x[j] / norm;
    }
    Some(normal)
}

/// `a·b` in about twice the working precision: exact to about `ε²` of `Σ|a_k b_k|`
/// (Ogita, Rump and Oishi's Dot2: error-free products by a fused multiply-add, and
/// error-free sums). For checking certified bounds against the rounding of plain dot
/// products; about five times their cost.
pub fn dot2<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let (mut hi, mut lo) = (0.0f64, 0.0f64);
    for k in 0..D {
        let p = a[k] * b[k];
        let pe = a[k].mul_add(b[k], -p);
        let s = hi + p;
        let z = s - hi;
        let se = (hi - (s - z)) + (p - z);
        hi = s;
        lo += pe + se;
    }
    hi + lo
}

#[cfg(test)]
mod tests;
