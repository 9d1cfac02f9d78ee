//! The minimum-volume enclosing ellipsoid of a point set (Khachiyan's algorithm), with
//! lower-dimensional point sets handled in their own subspace.

use crate::Error;
use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3};

/// An ellipsoid `{x : (x − c)ᵀ A (x − c) ≤ 1}` in R³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid3 {
    /// The centre `c`.
    pub center: Vector3<f64>,
    /// The shape matrix `A`, symmetric positive definite.
    pub shape: Matrix3<f64>,
    /// How many directions the points really spanned (0 to 3); the others got the floor
    /// semi-axis.
    pub rank: usize,
}

impl Ellipsoid3 {
    /// `(x − c)ᵀ A (x − c)`: at most 1 inside.
    pub fn level(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.center;
        d.dot(&(self.shape * d))
    }

    /// The semi-axes, longest first, with their unit directions.
    pub fn axes(&self) -> [(f64, Vector3<f64>); 3] {
        let eig = SymmetricEigen::new(self.shape);
        let mut axes: Vec<(f64, Vector3<f64>)> =
            (0..3).map(|i| (1.0 / eig.eigenvalues[i].sqrt(), eig.eigenvectors.column(i).into_owned())).collect();
        axes.sort_by(|a, b| b.0.total_cmp(&a.0));
        [axes[0], axes[1], axes[2]]
    }
}

/// Settings of [`mvee`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MveeConfig {
    /// Khachiyan's stopping rule: stop when no point lies beyond `(1 + tolerance)` of the
    /// current ellipsoid's level `k + 1` in the lifted space (dimensionless, positive).
    /// The result is then scaled to enclose every point exactly, and its volume is within
    /// a factor `exp((k + 1)·tolerance/2)` of the minimum's, `k` the points' dimension:
    /// its `−log det A` exceeds the dual bound `log det(k·Π(u))` of its own weights by
    /// `k·log` of the scaling, at most `(k + 1)·tolerance`.
    pub tolerance: f64,
    /// Khachiyan iterations at most; reaching it without meeting the tolerance is
    /// [`Error::EllipsoidNotConverged`].
    pub max_iterations: usize,
    /// A direction counts as spanned when the points' standard deviation along it exceeds
    /// this fraction of the largest (dimensionless).
    pub rank_tolerance: f64,
    /// The semi-axis given to directions the points do not span, in the points' unit.
    pub floor_semi_axis: f64,
}

/// The minimum-volume ellipsoid enclosing `points`, approximately (Khachiyan 1996, in
/// the form of Todd and Yıldırım, "On Khachiyan's algorithm for the computation of
/// minimum-volume enclosing ellipsoids", 2007).
///
/// Points that span fewer than three directions get the floor semi-axis in the others,
/// so the result is always a proper ellipsoid that encloses every point.
pub fn mvee(points: &[Vector3<f64>], config: &MveeConfig) -> Result<Ellipsoid3, Error> {
    if points.is_empty() {
        return Err(Error::NoSamples);
    }
    if let Some(p) = points.iter().find(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(Error::NonFiniteSample { value: [p.x, p.y, p.z] });
    }
    if !(config.floor_semi_axis.is_finite() && config.floor_semi_axis > 0.0) {
        return Err(Error::FloorSemiAxis { value: config.floor_semi_axis });
    }
    if !(config.tolerance.is_finite() && config.tolerance > 0.0) {
        return Err(Error::MveeSetting { what: "tolerance", value: config.tolerance });
    }
    if !(config.rank_tolerance.is_finite() && (0.0..1.0).contains(&config.rank_tolerance)) {
        return Err(Error::MveeSetting { what: "rank tolerance", value: config.rank_tolerance });
    }
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |m, p| m + p) / n;
    let cov = points.iter().fold(Matrix3::zeros(), |c, p| c + (p - mean) * (p - mean).transpose()) / n;
    let eig = SymmetricEigen::new(cov);
    let max_sd = eig.eigenvalues.max().max(0.0).sqrt();
    let spanned: Vec<usize> = (0..3)
        .filter(|&i| eig.eigenvalues[i].max(0.0).sqrt() > config.rank_tolerance * max_sd && max_sd > 0.0)
        .collect();
    let k = spanned.len();
    let basis: Vec<Vector3<f64>> = spanned.iter().map(|&i| eig.eigenvectors.column(i).into_owned()).collect();
    let null: Vec<Vector3<f64>> =
        (0..3).filter(|i| !spanned.contains(i)).map(|i| eig.eigenvectors.column(i).into_owned()).collect();
    let mut center = mean;
    let mut shape = Matrix3::zeros();
    if k > 0 {
        let y: Vec<DVector<f64>> =
            points.iter().map(|p| DVector::from_iterator(k, basis.iter().map(|b| b.dot(&(p - mean))))).collect();
        let (c, a) = khachiyan(&y, config)?;
        for (i, bi) in basis.iter().enumerate() {
            center += bi * c[i];
            for (j, bj) in basis.iter().enumerate() {
                shape += a[(i, j)] * bi * bj.transpose();
            }
        }
    }
    let floor = config.floor_semi_axis;
    for v in &null {
        shape += v * v.transpose() / (floor * floor);
    }
    Ok(Ellipsoid3 { center, shape, rank: k })
}

/// Khachiyan's algorithm in `k ≤ 3` dimensions: centre and shape of the enclosing
/// ellipsoid, on the vertices of the points' hull where that is cheaper.
fn khachiyan(y: &[DVector<f64>], config: &MveeConfig) -> Result<(DVector<f64>, DMatrix<f64>), Error> {
    match y[0].len() {
        1 => khachiyan_k::<1, 2>(y, config),
        2 => khachiyan_k::<2, 3>(y, config),
        _ => khachiyan_k::<3, 4>(y, config),
    }
}

/// The hull vertices of `points` in `K` dimensions, or all points if the hull fails.
fn hull_vertices<const K: usize>(points: &[[f64; K]]) -> Vec<[f64; K]> {
    match hull::ConvexHull::<K>::new(points, hull::HullConfig::default()) {
        Ok(h) => {
            let mut used = vec![false; points.len()];
            for f in h.facets() {
                for &v in f.vertices {
                    used[v as usize] = true;
                }
            }
            (0..points.len()).filter(|&i| used[i]).map(|i| points[i]).collect()
        }
        Err(_) => points.to_vec(),
    }
}

fn khachiyan_k<const K: usize, const K1: usize>(
    y: &[DVector<f64>],
    config: &MveeConfig,
) -> Result<(DVector<f64>, DMatrix<f64>), Error> {
    use nalgebra::{SMatrix, SVector};
    let all: Vec<[f64; K]> = y.iter().map(|p| std::array::from_fn(|i| p[i])).collect();
    // The minimum ellipsoid of a set is that of its hull's vertices.
    let pts = if K >= 2 && all.len() > 4 * K1 { hull_vertices::<K>(&all) } else { all.clone() };
    let n = pts.len();
    let d = K1 as f64;
    let q: Vec<SVector<f64, K1>> =
        pts.iter().map(|p| SVector::<f64, K1>::from_fn(|i, _| if i < K { p[i] } else { 1.0 })).collect();
    let mut u = vec![1.0 / n as f64; n];
    // Todd and Yıldırım's Khachiyan with away steps (their 2007 paper, algorithm WA-TY):
    // each step moves the weight towards the point farthest beyond the level `d`
    // (Khachiyan's step) or away from the weighted point farthest inside it, whichever
    // is farther off. Without the away steps, the weights of points inside the minimum
    // ellipsoid decay only sublinearly: 6 points in R³ were still 1.6·10⁻⁶ off after 10⁶
    // steps, and the main job's torque hull (96 points) 1.5·10⁻⁵ after 200,000.
    let mut iterations = 0;
    loop {
        let mut x = SMatrix::<f64, K1, K1>::zeros();
        for (qi, &ui) in q.iter().zip(&u) {
            x += ui * qi * qi.transpose();
        }
        let xinv = x.try_inverse().ok_or(Error::Degenerate)?;
        let m: Vec<f64> = q.iter().map(|qi| qi.dot(&(xinv * qi))).collect();
        let (far, m_far) =
            m.iter().copied().enumerate().fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        let (near, m_near) = m
            .iter()
            .copied()
            .enumerate()
            .filter(|&(i, _)| u[i] > 0.0 && u[i] < 1.0)
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let beyond = m_far / d - 1.0;
        if beyond <= config.tolerance {
            break;
        }
        if iterations == config.max_iterations {
            return Err(Error::EllipsoidNotConverged { iterations, beyond });
        }
        iterations += 1;
        // The step that maximises log det X along the move (negative: away).
        let (j, step) = if beyond >= 1.0 - m_near / d {
            (far, (m_far - d) / (d * (m_far - 1.0)))
        } else {
            // `m ≥ 1` for every point (1 at the weighted centre); below it is rounding.
            let optimal = if m_near > 1.0 { (m_near - d) / (d * (m_near - 1.0)) } else { f64::NEG_INFINITY };
            (near, optimal.max(-u[near] / (1.0 - u[near])))
        };
        for ui in u.iter_mut() {
            *ui *= 1.0 - step;
        }
        u[j] = (u[j] + step).max(0.0);
    }
    let p: Vec<SVector<f64, K>> = pts.iter().map(|p| SVector::<f64, K>::from_fn(|i, _| p[i])).collect();
    let c = p.iter().zip(&u).fold(SVector::<f64, K>::zeros(), |acc, (pi, &ui)| acc + ui * pi);
    let mut s = SMatrix::<f64, K, K>::zeros();
    for (pi, &ui) in p.iter().zip(&u) {
        s += ui * pi * pi.transpose();
    }
    s -= c * c.transpose();
    let mut a = s.try_inverse().ok_or(Error::Degenerate)? / K as f64;
    // Enclose every point exactly: Khachiyan's answer is within (1 + tolerance) only.
    let worst = all
        .iter()
        .map(|pa| {
            let v = SVector::<f64, K>::from_fn(|i, _| pa[i]) - c;
            v.dot(&(a * v))
        })
        .fold(0.0f64, f64::max);
    if worst > 1.0 {
        a /= worst;
    }
    Ok((DVector::from_iterator(K, c.iter().copied()), DMatrix::from_iterator(K, K, a.iter().copied())))
}
