//! Sharp edges, found by dihedral angle, and the distance from a point to the nearest
//! one: the planner's edge check (§6.6.1) rejects contacts close to them.

use crate::Mesh;
use crate::topology::edge_map;
use nalgebra::Point3;

/// Default [`SharpEdges::new`] threshold: normals of adjacent triangles more than 30°
/// apart, in rad.
pub const DEFAULT_SHARP_ANGLE: f64 = std::f64::consts::PI / 6.0;

/// The sharp edges of a mesh as segments.
#[derive(Debug, Clone, PartialEq)]
pub struct SharpEdges {
    segments: Vec<[Point3<f64>; 2]>,
}

impl SharpEdges {
    /// Edges whose two triangles' normals differ by more than `angle` (rad), plus every
    /// boundary and non-manifold edge (the rim of an open mesh is an edge to a finger).
    pub fn new(mesh: &Mesh, angle: f64) -> Self {
        let cos = angle.cos();
        let mut segments = Vec::new();
        for (&(a, b), users) in &edge_map(mesh) {
            let sharp = match users[..] {
                [(s, _), (t, _)] => {
                    let (n, m) = (mesh.area_normal(s as usize), mesh.area_normal(t as usize));
                    let (ln, lm) = (n.norm(), m.norm());
                    ln > 0.0 && lm > 0.0 && n.dot(&m) / (ln * lm) < cos
                }
                _ => true,
            };
            if sharp {
                segments.push([mesh.vertices()[a as usize], mesh.vertices()[b as usize]]);
            }
        }
        segments
            .sort_by(|p, q| p[0].x.total_cmp(&q[0].x).then(p[0].y.total_cmp(&q[0].y)).then(p[0].z.total_cmp(&q[0].z)));
        Self { segments }
    }

    /// The segments.
    pub fn segments(&self) -> &[[Point3<f64>; 2]] {
        &self.segments
    }

    /// The total length, in m.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|[a, b]| (b - a).norm()).sum()
    }

    /// The distance from `p` to the nearest sharp edge, in m; infinite when there is none.
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        self.segments.iter().map(|s| segment_distance(p, s)).fold(f64::INFINITY, f64::min)
    }
}

fn segment_distance(p: &Point3<f64>, [a, b]: &[Point3<f64>; 2]) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&d) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).norm()
}
