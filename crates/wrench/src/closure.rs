//! A fast force-closure decision: Wolfe's minimum-norm-point algorithm on the support
//! function of the wrench set (the GJK idea in six dimensions).
//!
//! A grasp is force closure when the origin lies in the interior of its wrench set.
//! Wolfe's algorithm keeps a simplex `S` of at most seven true points of the set and
//! the point `x` of `conv(S)` nearest the origin:
//!
//! - the support value `h(u)` in the unit direction `u = −x / ‖x‖` is an upper bound on
//!   Q (as in §6.3.3); `h(u) ≤ zero_support` proves that the grasp is **not** force
//!   closure, with `u` as the witness;
//! - otherwise the support point is added, and `x` moves to the nearest point of the new
//!   simplex, dropping the points it no longer needs;
//! - when seven points enclose the origin, the simplex is an inner polytope of the set,
//!   and the smallest distance from the origin to its facets, if above `zero_support`,
//!   proves force closure with that distance as a lower bound on Q.
//!
//! Both proofs are the ones of the hull algorithm (a support value, an inner polytope),
//! so the two agree wherever both decide. When rounding stalls the iteration, or it runs
//! out of [`MAX_STEPS`], the caller falls back on the hull.

use crate::gws::Support;
use crate::quality::POINT_ROUNDING;
use grasp::{Bounds, Quality, QualityReport, Witness, Wrench};
use nalgebra::SMatrix;

/// Support queries before the decision is left to the hull algorithm.
pub const MAX_STEPS: usize = 64;

/// The decision of [`force_closure`]: a quality report with the bounds of its proof, or
/// `None` when it could not decide.
///
/// `center` is the TWS ball's centre as in [`crate::ball_quality`] (zero for the sphere
/// TWS); `zero_support` (N) is the support value that counts as zero.
pub fn force_closure<S: Support>(
    space: &S,
    initial: &[Wrench],
    center: &Wrench,
    zero_support: f64,
) -> Option<QualityReport> {
    let scale = initial.iter().map(|w| w.norm()).fold(0.0, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    // Start from the initial point nearest the origin.
    let start = *initial.iter().min_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))?;
    let mut simplex = Simplex { points: [start; 7], weights: [1.0; 7], gram: [[0.0; 7]; 7], len: 0 };
    simplex.push(start, 1.0);
    let mut x = start;
    let mut upper = f64::INFINITY;
    // The largest coordinate of the points met so far, for the support values' rounding.
    let mut largest = initial.iter().map(|w| w.amax()).fold(0.0, f64::max);
    for step in 0..MAX_STEPS {
        let norm = x.norm();
        if norm <= 1e-12 * scale {
            // The origin is (to rounding) in conv(S): proven inside only by a full simplex.
            return enclosing(simplex.points(), center, upper, zero_support, step);
        }
        let u = -x / norm;
        let (h, w) = space.support(&u);
        // The support value is the true one to rounding (as in the hull algorithm's
        // bounds): the witness and the upper bound allow for it.
        largest = largest.max(w.amax());
        let rounding = POINT_ROUNDING * largest;
        if h <= zero_support {
            let report = QualityReport {
                quality: Quality::NotForceClosure(Witness { direction: u, support: h + rounding }),
                iterations: step,
                n_vertices: simplex.len,
                n_facets: 0,
            };
            return Some(report);
        }
        upper = upper.min((h + rounding) / (1.0 + u.dot(center)));
        // A full simplex whose nearest point is not the origin means rounding went wrong
        // in the minor cycle (seven affinely independent points span R⁶): leave it to the
        // hull. Cycling is bounded by `MAX_STEPS`.
        if simplex.len >= 7 {
            return None;
        }
        simplex.push(w, 0.0);
        x = nearest_in(&mut simplex)?;
    }
    None
}

/// At most seven points of the set with their convex weights: the simplex of Wolfe's
/// algorithm, kept on the stack.
struct Simplex {
    points: [Wrench; 7],
    weights: [f64; 7],
    /// The points' dot products, kept up to date as points come and go.
    gram: [[f64; 7]; 7],
    len: usize,
}

impl Simplex {
    fn points(&self) -> &[Wrench] {
        &self.points[..self.len]
    }

    fn push(&mut self, w: Wrench, weight: f64) {
        let n = self.len;
        self.points[n] = w;
        self.weights[n] = weight;
        for i in 0..=n {
            let d = self.points[i].dot(&w);
            self.gram[i][n] = d;
            self.gram[n][i] = d;
        }
        self.len += 1;
    }

    fn swap_remove(&mut self, i: usize) {
        self.len -= 1;
        let last = self.len;
        self.points[i] = self.points[last];
        self.weights[i] = self.weights[last];
        self.gram[i] = self.gram[last];
        for row in &mut self.gram[..last] {
            row[i] = row[last];
        }
        self.gram[i][i] = self.gram[last][last];
    }
}

/// Wolfe's minor cycle: moves the weights to the point of `conv(simplex)` nearest the
/// origin, dropping the points that end with weight zero; returns that point.
fn nearest_in(simplex: &mut Simplex) -> Option<Wrench> {
    for _ in 0..8 {
        let n = simplex.len;
        let affine = affine_nearest(&simplex.gram, n)?;
        if affine[..n].iter().all(|&a| a > 0.0) {
            simplex.weights[..n].copy_from_slice(&affine[..n]);
            break;
        }
        // Step from the current weights toward the affine minimiser until a weight
        // reaches zero, and drop that point.
        let mut theta = 1.0f64;
        for (&l, &a) in simplex.weights[..n].iter().zip(&affine) {
            if a <= 0.0 && l - a > 0.0 {
                theta = theta.min(l / (l - a));
            }
        }
        for (l, a) in simplex.weights[..n].iter_mut().zip(&affine) {
            *l = (1.0 - theta) * *l + theta * a;
        }
        let mut i = 0;
        while i < simplex.len {
            if simplex.weights[i] <= 1e-15 {
                simplex.swap_remove(i);
            } else {
                i += 1;
            }
        }
        if simplex.len == 0 {
            return None;
        }
        let total: f64 = simplex.weights[..simplex.len].iter().sum();
        simplex.weights[..simplex.len].iter_mut().for_each(|l| *l /= total);
    }
    Some(simplex.points().iter().zip(&simplex.weights).map(|(p, &l)| p * l).sum())
}

/// The affine weights (summing to 1, the first `n` entries) of the point nearest the
/// origin of the affine hull of `n` points with Gram matrix `gram`, from the bordered
/// system, solved by Gaussian
/// elimination with partial pivoting on the stack; `None` when the points are affinely
/// dependent to rounding.
fn affine_nearest(gram: &[[f64; 7]; 7], n: usize) -> Option<[f64; 7]> {
    let mut out = [0.0; 7];
    if n == 1 {
        out[0] = 1.0;
        return Some(out);
    }
    // Rows 0..n: [G | 1 | 0], row n: [1 … 1 | 0 | 1]; the last column is the right side.
    let size = n + 1;
    let mut m = [[0.0f64; 9]; 8];
    for i in 0..n {
        for j in 0..n {
            m[i][j] = gram[i][j];
        }
        m[i][n] = 1.0;
        m[n][i] = 1.0;
    }
    m[n][size] = 1.0;
    for c in 0..size {
        let pivot = (c..size).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[pivot][c] == 0.0 || !m[pivot][c].is_finite() {
            return None;
        }
        m.swap(c, pivot);
        for r in c + 1..size {
            let factor = m[r][c] / m[c][c];
            if factor != 0.0 {
                let (above, below) = m.split_at_mut(r);
                for (x, &p) in below[0][c..=size].iter_mut().zip(&above[c][c..=size]) {
                    *x -= factor * p;
                }
            }
        }
    }
    let mut x = [0.0f64; 8];
    for r in (0..size).rev() {
        let tail: f64 = (r + 1..size).map(|k| m[r][k] * x[k]).sum();
        x[r] = (m[r][size] - tail) / m[r][r];
    }
    out[..n].copy_from_slice(&x[..n]);
    out[..n].iter().all(|w| w.is_finite()).then_some(out)
}

/// The proof of force closure from a simplex that contains the origin: with seven
/// affinely independent points, the barycentric coordinates `λ(w) = A⁻¹ [w; 1]` give each
/// facet `λ_i = 0` its outward normal `n_i = −g_i / ‖g_i‖` (`g_i` the gradient of `λ_i`),
/// and the origin is inside when every `λ_i(0) > 0`.
///
/// Each facet's offset is taken as `b_i = min_{j ≠ i} n_i·p_j` less the rounding
/// ([`POINT_ROUNDING`] of the largest coordinate), not as `λ_i(0)/‖g_i‖`:
/// every point of the facet then has `n_i·x ≥ b_i` whatever the error in `n_i`, which for
/// a flat simplex can be large; the ball measure is at least `min b_i / (1 + n_i·c)`.
fn enclosing(simplex: &[Wrench], center: &Wrench, upper: f64, zero_support: f64, step: usize) -> Option<QualityReport> {
    if simplex.len() != 7 {
        return None;
    }
    let mut a = SMatrix::<f64, 7, 7>::zeros();
    for (j, p) in simplex.iter().enumerate() {
        for k in 0..6 {
            a[(k, j)] = p[k];
        }
        a[(6, j)] = 1.0;
    }
    let inverse = a.try_inverse()?;
    let rounding = POINT_ROUNDING * simplex.iter().map(|p| p.amax()).fold(0.0, f64::max);
    let mut lower = f64::INFINITY;
    for i in 0..7 {
        let at_origin = inverse[(i, 6)];
        let g = Wrench::from_fn(|k, _| inverse[(i, k)]);
        let length = g.norm();
        if !(at_origin > 0.0 && length > 0.0 && length.is_finite()) {
            return None;
        }
        let normal = -g / length;
        let offset =
            (0..7).filter(|&j| j != i).map(|j| normal.dot(&simplex[j])).fold(f64::INFINITY, f64::min) - rounding;
        lower = lower.min(offset / (1.0 + normal.dot(center)));
    }
    (lower > zero_support && lower <= upper).then_some(QualityReport {
        quality: Quality::ForceClosure(Bounds { lower, upper }),
        iterations: step,
        n_vertices: 7,
        n_facets: 7,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A regular 6-simplex centred at the origin with circumradius `radius`: the vertices
    /// `e_i − (1/7)·1` of R⁷ reflected (Householder) into the first six coordinates.
    fn regular_simplex(radius: f64) -> Vec<Wrench> {
        let u = 7f64.sqrt().recip();
        let mut w = [u; 7];
        w[6] -= 1.0;
        let ww: f64 = w.iter().map(|x| x * x).sum();
        (0..7)
            .map(|i| {
                let v: [f64; 7] = std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 } - 1.0 / 7.0);
                let vw: f64 = v.iter().zip(&w).map(|(a, b)| a * b).sum();
                let r: [f64; 7] = std::array::from_fn(|k| v[k] - 2.0 * vw / ww * w[k]);
                let scale = radius / (6.0f64 / 7.0).sqrt();
                Wrench::from_fn(|k, _| r[k] * scale)
            })
            .collect()
    }

    proptest! {
        /// The proof of force closure from a simplex around the origin, against the closed
        /// form for a regular simplex: the facet opposite `v_i` has the outward normal
        /// `−v_i/R` and lies `R/6` from the centre, so the largest `k` with
        /// `k·(c + B)` inside is `min_i (R/6) / (1 − v_i·c/R)`. The certified value must not
        /// exceed it and may fall short by the rounding allowance alone.
        #[test]
        fn the_enclosing_simplex_certifies_its_ball(
            exponent in -3i32..=3,
            c in proptest::collection::vec(-0.35f64..0.35, 6),
        ) {
            let radius = 10f64.powi(exponent);
            let simplex = regular_simplex(radius);
            let center = Wrench::from_fn(|k, _| c[k]);
            let exact = simplex
                .iter()
                .map(|v| (radius / 6.0) / (1.0 - v.dot(&center) / radius))
                .fold(f64::INFINITY, f64::min);
            let Some(report) = enclosing(&simplex, &center, f64::INFINITY, 1e-300, 3) else {
                return Err(TestCaseError::fail("no proof, though the origin is inside"));
            };
            let Quality::ForceClosure(b) = report.quality else {
                return Err(TestCaseError::fail(format!("{:?}", report.quality)));
            };
            let allowance = 4.0 * POINT_ROUNDING * radius / (1.0 - center.norm());
            prop_assert!(b.lower <= exact && b.lower >= exact - allowance, "{} against {exact}", b.lower);
            prop_assert_eq!(b.upper, f64::INFINITY);
        }

        /// Wolfe's minor cycle, started as the major cycle starts it (positive weights on
        /// a corral, weight zero on a new point): it ends on a subset of the points whose
        /// weights are positive and sum to 1, at the point of their affine hull nearest the
        /// origin (every one of them has `x·p = ‖x‖²`), and no farther from the origin
        /// than it started. Checked on the optimality condition, not on another solver.
        #[test]
        fn the_minor_cycle_descends_to_a_corral_minimiser(
            coords in proptest::collection::vec(-1.0f64..1.0, 12..=42),
            raw in proptest::collection::vec(0.05f64..1.0, 6),
            shift in -0.6f64..0.6,
        ) {
            let n = coords.len() / 6;
            let points: Vec<Wrench> = (0..n).map(|i| Wrench::from_fn(|k, _| coords[6 * i + k] + shift)).collect();
            let total: f64 = raw[..n - 1].iter().sum();
            let mut simplex = Simplex { points: [Wrench::zeros(); 7], weights: [0.0; 7], gram: [[0.0; 7]; 7], len: 0 };
            for (i, p) in points.iter().enumerate() {
                simplex.push(*p, if i + 1 < n { raw[i] / total } else { 0.0 });
            }
            let start: Wrench = points.iter().zip(&simplex.weights).map(|(p, &l)| p * l).sum();
            let Some(x) = nearest_in(&mut simplex) else {
                return Err(TestCaseError::fail("random points are affinely independent"));
            };
            let corral = simplex.points();
            let weights = &simplex.weights[..simplex.len];
            prop_assert!(!corral.is_empty() && corral.iter().all(|p| points.contains(p)));
            prop_assert!(weights.iter().all(|&l| l > 0.0), "{weights:?}");
            prop_assert!((weights.iter().sum::<f64>() - 1.0).abs() <= 1e-12, "{weights:?}");
            let xx = x.norm_squared();
            for p in corral {
                prop_assert!((x.dot(p) - xx).abs() <= 1e-9, "x·p {} against ‖x‖² {xx}", x.dot(p));
            }
            prop_assert!(x.norm() <= start.norm() + 1e-12, "{} from {}", x.norm(), start.norm());
        }
    }
}
