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
use grasp::{Bounds, Quality, QualityReport, Witness, Wrench};
use nalgebra::{DMatrix, DVector};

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
    let mut simplex = vec![start];
    let mut weights = vec![1.0];
    let mut x = start;
    let mut upper = f64::INFINITY;
    for step in 0..MAX_STEPS {
        let norm = x.norm();
        if norm <= 1e-12 * scale {
            // The origin is (to rounding) in conv(S): proven inside only by a full simplex.
            return enclosing(&simplex, center, upper, zero_support, step);
        }
        let u = -x / norm;
        let (h, w) = space.support(&u);
        if h <= zero_support {
            let report = QualityReport {
                quality: Quality::NotForceClosure(Witness { direction: u, support: h }),
                iterations: step,
                n_vertices: simplex.len(),
                n_facets: 0,
            };
            return Some(report);
        }
        upper = upper.min(h / (1.0 + u.dot(center)));
        // A full simplex whose nearest point is not the origin means rounding went wrong
        // in the minor cycle (seven affinely independent points span R⁶): leave it to the
        // hull. Cycling is bounded by `MAX_STEPS`.
        if simplex.len() >= 7 {
            return None;
        }
        simplex.push(w);
        weights.push(0.0);
        x = nearest_in(&mut simplex, &mut weights)?;
    }
    None
}

/// Wolfe's minor cycle: moves the weights to the point of `conv(simplex)` nearest the
/// origin, dropping the points that end with weight zero; returns that point.
fn nearest_in(simplex: &mut Vec<Wrench>, weights: &mut Vec<f64>) -> Option<Wrench> {
    for _ in 0..8 {
        let affine = affine_nearest(simplex)?;
        if affine.iter().all(|&a| a > 0.0) {
            *weights = affine;
            break;
        }
        // Step from the current weights toward the affine minimiser until a weight
        // reaches zero, and drop that point.
        let mut theta = 1.0f64;
        for (&l, &a) in weights.iter().zip(&affine) {
            if a <= 0.0 && l - a > 0.0 {
                theta = theta.min(l / (l - a));
            }
        }
        for (l, a) in weights.iter_mut().zip(&affine) {
            *l = (1.0 - theta) * *l + theta * a;
        }
        let mut i = 0;
        while i < simplex.len() {
            if weights[i] <= 1e-15 {
                simplex.swap_remove(i);
                weights.swap_remove(i);
            } else {
                i += 1;
            }
        }
        if simplex.is_empty() {
            return None;
        }
        let total: f64 = weights.iter().sum();
        weights.iter_mut().for_each(|l| *l /= total);
    }
    Some(simplex.iter().zip(weights.iter()).map(|(p, &l)| p * l).sum())
}

/// The affine weights (summing to 1) of the point of `aff(points)` nearest the origin,
/// from the bordered Gram system; `None` when the points are affinely dependent to
/// rounding.
fn affine_nearest(points: &[Wrench]) -> Option<Vec<f64>> {
    let n = points.len();
    if n == 1 {
        return Some(vec![1.0]);
    }
    let mut m = DMatrix::zeros(n + 1, n + 1);
    let mut rhs = DVector::zeros(n + 1);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = points[i].dot(&points[j]);
        }
        m[(i, n)] = 1.0;
        m[(n, i)] = 1.0;
    }
    rhs[n] = 1.0;
    let solution = m.lu().solve(&rhs)?;
    let weights: Vec<f64> = solution.iter().take(n).copied().collect();
    weights.iter().all(|w| w.is_finite()).then_some(weights)
}

/// The proof of force closure from a simplex that contains the origin: with seven
/// affinely independent points, the barycentric coordinates `λ(w) = A⁻¹ [w; 1]` give each
/// facet `λ_i = 0` as `n_i·w ≤ b_i` with `n_i = −g_i / ‖g_i‖` and `b_i = λ_i(0) / ‖g_i‖`
/// (`g_i` the gradient of `λ_i`); the ball measure is at least `min b_i / (1 + n_i·c)`.
fn enclosing(simplex: &[Wrench], center: &Wrench, upper: f64, zero_support: f64, step: usize) -> Option<QualityReport> {
    if simplex.len() != 7 {
        return None;
    }
    let mut a = DMatrix::zeros(7, 7);
    for (j, p) in simplex.iter().enumerate() {
        for k in 0..6 {
            a[(k, j)] = p[k];
        }
        a[(6, j)] = 1.0;
    }
    let inverse = a.try_inverse()?;
    let mut lower = f64::INFINITY;
    for i in 0..7 {
        let at_origin = inverse[(i, 6)];
        let g = Wrench::from_fn(|k, _| inverse[(i, k)]);
        let length = g.norm();
        if !(at_origin > 0.0 && length > 0.0 && length.is_finite()) {
            return None;
        }
        let normal = -g / length;
        let offset = at_origin / length;
        lower = lower.min(offset / (1.0 + normal.dot(center)));
    }
    (lower > zero_support && lower <= upper).then_some(QualityReport {
        quality: Quality::ForceClosure(Bounds { lower, upper }),
        iterations: step,
        n_vertices: 7,
        n_facets: 7,
    })
}
