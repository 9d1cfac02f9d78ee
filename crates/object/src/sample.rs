//! Area-weighted uniform sampling of the surface, with outward normals.

use crate::Mesh;
use nalgebra::{Point3, Unit, Vector3};
use rand::{Rng, RngExt};

/// A point on the surface with the outward unit normal of its triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// The point, in m.
    pub point: Point3<f64>,
    /// The outward unit normal (for an oriented mesh).
    pub normal: Unit<Vector3<f64>>,
    /// The triangle it lies on.
    pub triangle: usize,
}

/// Draws points uniformly by area from a mesh: build once per object, draw often.
#[derive(Debug, Clone)]
pub struct SurfaceSampler {
    cumulative: Vec<f64>,
    normals: Vec<Unit<Vector3<f64>>>,
    triangles: Vec<usize>,
}

impl SurfaceSampler {
    /// The sampler of `mesh`; triangles without area are never drawn. `None` when the
    /// mesh has no area at all.
    pub fn new(mesh: &Mesh) -> Option<Self> {
        let mut cumulative = Vec::new();
        let mut normals = Vec::new();
        let mut triangles = Vec::new();
        let mut total = 0.0;
        for t in 0..mesh.triangles().len() {
            let n = mesh.area_normal(t);
            let a = 0.5 * n.norm();
            if a > 0.0 && a.is_finite() {
                total += a;
                cumulative.push(total);
                normals.push(Unit::new_normalize(n));
                triangles.push(t);
            }
        }
        (total > 0.0).then_some(Self { cumulative, normals, triangles })
    }

    /// The total area sampled, in m².
    pub fn area(&self) -> f64 {
        *self.cumulative.last().expect("non-empty")
    }

    /// One uniform sample.
    pub fn sample(&self, mesh: &Mesh, rng: &mut impl Rng) -> SurfaceSample {
        let x = rng.random_range(0.0..self.area());
        let i = self.cumulative.partition_point(|&c| c <= x).min(self.cumulative.len() - 1);
        let t = self.triangles[i];
        let [a, b, c] = mesh.corners(t);
        let (r1, r2): (f64, f64) = (rng.random(), rng.random());
        let s = r1.sqrt();
        let point = a + (b - a) * (s * (1.0 - r2)) + (c - a) * (s * r2);
        SurfaceSample { point, normal: self.normals[i], triangle: t }
    }

    /// `n` uniform samples.
    pub fn samples(&self, mesh: &Mesh, n: usize, rng: &mut impl Rng) -> Vec<SurfaceSample> {
        (0..n).map(|_| self.sample(mesh, rng)).collect()
    }
}
