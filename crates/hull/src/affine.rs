//! The affine hull of a point set: its dimension, a spanning subset and orthonormal
//! bases of its direction space and of the complement.

/// The affine hull of a finite point set, found greedily (farthest point first).
#[derive(Debug, Clone, PartialEq)]
pub struct AffineHull<const D: usize> {
    spanning: Vec<usize>,
    origin: [f64; D],
    basis: Vec<[f64; D]>,
}

impl<const D: usize> AffineHull<D> {
    /// The affine dimension: 0 for one point (or none), up to `D`.
    pub fn dim(&self) -> usize {
        self.basis.len()
    }

    /// Indices of `dim + 1` affinely independent input points that span the hull.
    pub fn spanning_indices(&self) -> &[usize] {
        &self.spanning
    }

    /// A point of the affine hull (the first spanning point).
    pub fn origin(&self) -> [f64; D] {
        self.origin
    }

    /// An orthonormal basis of the direction space.
    pub fn basis(&self) -> &[[f64; D]] {
        &self.basis
    }

    /// An orthonormal basis of the orthogonal complement of the direction space: the
    /// normals of the hyperplanes that contain every point.
    pub fn normals(&self) -> Vec<[f64; D]> {
        let mut all = self.basis.clone();
        let mut normals = Vec::new();
        for k in 0..D {
            let mut e = [0.0; D];
            e[k] = 1.0;
            if let Some(v) = orthonormalise(e, &all, 1e-6) {
                all.push(v);
                normals.push(v);
            }
        }
        normals
    }
}

fn residual<const D: usize>(mut v: [f64; D], basis: &[[f64; D]]) -> [f64; D] {
    // Two passes of modified Gram–Schmidt keep the residual orthogonal in floating point.
    for _ in 0..2 {
        for b in basis {
            let c: f64 = (0..D).map(|i| v[i] * b[i]).sum();
            for i in 0..D {
                v[i] -= c * b[i];
            }
        }
    }
    v
}

fn norm<const D: usize>(v: &[f64; D]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn orthonormalise<const D: usize>(v: [f64; D], basis: &[[f64; D]], min_norm: f64) -> Option<[f64; D]> {
    let r = residual(v, basis);
    let n = norm(&r);
    (n > min_norm).then(|| r.map(|x| x / n))
}

/// The affine hull of `points`: a direction counts when some point lies further than
/// `tolerance` (in the points' unit) from the hull of the points chosen so far.
///
/// Non-finite coordinates are skipped.
pub fn affine_hull<const D: usize>(points: &[[f64; D]], tolerance: f64) -> AffineHull<D> {
    let finite: Vec<usize> = (0..points.len()).filter(|&i| points[i].iter().all(|x| x.is_finite())).collect();
    let Some(&first) = finite.first() else {
        return AffineHull { spanning: Vec::new(), origin: [0.0; D], basis: Vec::new() };
    };
    let dist = |a: &[f64; D], b: &[f64; D]| norm(&std::array::from_fn::<f64, D, _>(|i| a[i] - b[i]));
    // Start from an extreme point: the one farthest from the first.
    let start = *finite
        .iter()
        .max_by(|&&a, &&b| dist(&points[a], &points[first]).total_cmp(&dist(&points[b], &points[first])))
        .expect("non-empty");
    let origin = points[start];
    let mut spanning = vec![start];
    let mut basis: Vec<[f64; D]> = Vec::new();
    while basis.len() < D {
        let mut best = None;
        let mut best_h = tolerance;
        for &i in &finite {
            let d: [f64; D] = std::array::from_fn(|k| points[i][k] - origin[k]);
            let h = norm(&residual(d, &basis));
            if h > best_h {
                best_h = h;
                best = Some(i);
            }
        }
        let Some(i) = best else { break };
        let d: [f64; D] = std::array::from_fn(|k| points[i][k] - origin[k]);
        let r = residual(d, &basis);
        basis.push(r.map(|x| x / best_h));
        spanning.push(i);
    }
    AffineHull { spanning, origin, basis }
}
