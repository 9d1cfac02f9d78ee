//! A convex hull whose support point is found by climbing its edge graph.
//!
//! parry's [`ConvexPolyhedron`] finds a support point by scanning every vertex. A link
//! mesh's hull has hundreds of vertices (641 for the Barrett BH282's fingertip), and GJK
//! and the depth's hull ask for a support point many times per triangle the link
//! overlaps, so the scan dominated the collision checks of real hands (56 % of a
//! planning run on the BH282). On a convex polytope, a vertex that no edge neighbour beats along a direction
//! is a maximiser along it (the simplex method's optimality test), so climbing from a
//! vertex to a better neighbour until none is better gives the same support value as the
//! scan, after visiting a few vertices. Every other query goes to the hull itself.

use parry3d_f64::bounding_volume::{Aabb, BoundingSphere};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::{Pose, Real, Vector};
use parry3d_f64::query::{PointProjection, PointQuery, Ray, RayCast, RayIntersection};
use parry3d_f64::shape::{ConvexPolyhedron, FeatureId, PolygonalFeatureMap, Shape, ShapeType, SupportMap, TypedShape};

/// Fixed directions whose maximising vertices are the climbs' starting points: the
/// cube's 6 face, 12 edge and 8 corner directions. A climb starts from the vertex of the
/// direction nearest the one asked for, so it starts near its end and the result does not
/// depend on earlier calls.
const STARTS: [[f64; 3]; 26] = {
    let mut d = [[0.0; 3]; 26];
    let mut n = 0;
    let mut i = 0;
    while i < 27 {
        let v = [(i % 3) as f64 - 1.0, ((i / 3) % 3) as f64 - 1.0, (i / 9) as f64 - 1.0];
        if i != 13 {
            d[n] = v;
            n += 1;
        }
        i += 1;
    }
    d
};

/// A convex hull with its vertices' edge neighbours (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct ClimbingHull {
    hull: ConvexPolyhedron,
    /// `neighbours[first[v]..first[v + 1]]` are the vertices sharing an edge with `v`.
    first: Vec<u32>,
    neighbours: Vec<u32>,
    /// [`STARTS`] scaled to unit length, and the vertex maximising each.
    directions: [Vector; 26],
    starts: [u32; 26],
    /// The faces' planes: outward unit normal and offset (`n·x ≤ b` inside), local frame.
    planes: Vec<(Vector, f64)>,
}

impl ClimbingHull {
    pub(crate) fn new(hull: ConvexPolyhedron) -> Self {
        let n = hull.points().len();
        let mut lists = vec![Vec::new(); n];
        for e in hull.edges() {
            let [a, b] = e.vertices;
            lists[a as usize].push(b);
            lists[b as usize].push(a);
        }
        let mut first = Vec::with_capacity(n + 1);
        let mut neighbours = Vec::new();
        for list in &mut lists {
            first.push(neighbours.len() as u32);
            list.sort_unstable();
            list.dedup();
            neighbours.extend_from_slice(list);
        }
        first.push(neighbours.len() as u32);
        let scan = |d: Vector| {
            (0..n).max_by(|&a, &b| hull.points()[a].dot(d).total_cmp(&hull.points()[b].dot(d))).unwrap_or(0) as u32
        };
        let directions = STARTS.map(|d| Vector::new(d[0], d[1], d[2]).normalize());
        let starts = directions.map(scan);
        let planes = hull
            .faces()
            .iter()
            .map(|f| {
                let v = hull.vertices_adj_to_face()[f.first_vertex_or_edge as usize];
                (f.normal, f.normal.dot(hull.points()[v as usize]))
            })
            .collect();
        Self { hull, first, neighbours, directions, starts, planes }
    }

    /// The index of a vertex maximising `dir`.
    fn climb(&self, dir: Vector) -> usize {
        let points = self.hull.points();
        let mut start = 0;
        let mut nearest = f64::NEG_INFINITY;
        for (i, d) in self.directions.iter().enumerate() {
            let c = d.dot(dir);
            if c > nearest {
                (start, nearest) = (i, c);
            }
        }
        let mut v = self.starts[start] as usize;
        let mut best = points[v].dot(dir);
        // Each step strictly raises the value, so no vertex is visited twice and the
        // climb ends; a NaN direction compares false and ends it at once.
        loop {
            let mut next = None;
            for &w in &self.neighbours[self.first[v] as usize..self.first[v + 1] as usize] {
                let value = points[w as usize].dot(dir);
                if value > best {
                    best = value;
                    next = Some(w as usize);
                }
            }
            match next {
                Some(w) => v = w,
                None => return v,
            }
        }
    }
}

impl ClimbingHull {
    /// Whether a face of the hull shows that the triangle with these vertices (in the
    /// hull's frame) sinks at most `floor` (m) into it: pushing the triangle out along a
    /// face's normal `n` by `b − min n·v` separates them, so the penetration depth is at
    /// most that (the separating-axis bound). `hint` is the face to try first, and on
    /// success the face that showed it.
    pub(crate) fn shallow(&self, triangle: &[Vector; 3], floor: f64, hint: &mut usize) -> bool {
        let push = |(n, b): &(Vector, f64)| b - n.dot(triangle[0]).min(n.dot(triangle[1])).min(n.dot(triangle[2]));
        if self.planes.get(*hint).is_some_and(|p| push(p) <= floor) {
            return true;
        }
        match self.planes.iter().position(|p| push(p) <= floor) {
            Some(j) => {
                *hint = j;
                true
            }
            None => false,
        }
    }
}

impl SupportMap for ClimbingHull {
    fn local_support_point(&self, dir: Vector) -> Vector {
        match self.hull.points().len() {
            0 => Vector::ZERO,
            _ => self.hull.points()[self.climb(dir)],
        }
    }
}

impl PolygonalFeatureMap for ClimbingHull {
    fn local_support_feature(&self, dir: Vector, out: &mut parry3d_f64::shape::PolygonalFeature) {
        self.hull.local_support_feature(dir, out)
    }
}

impl PointQuery for ClimbingHull {
    fn project_local_point(&self, pt: Vector, solid: bool) -> PointProjection {
        self.hull.project_local_point(pt, solid)
    }

    fn project_local_point_and_get_feature(&self, pt: Vector) -> (PointProjection, FeatureId) {
        self.hull.project_local_point_and_get_feature(pt)
    }
}

impl RayCast for ClimbingHull {
    fn cast_local_ray_and_get_normal(&self, ray: &Ray, max: Real, solid: bool) -> Option<RayIntersection> {
        self.hull.cast_local_ray_and_get_normal(ray, max, solid)
    }
}

impl Shape for ClimbingHull {
    fn compute_local_aabb(&self) -> Aabb {
        self.hull.compute_local_aabb()
    }

    fn compute_local_bounding_sphere(&self) -> BoundingSphere {
        self.hull.compute_local_bounding_sphere()
    }

    fn compute_aabb(&self, position: &Pose) -> Aabb {
        self.hull.compute_aabb(position)
    }

    fn clone_dyn(&self) -> Box<dyn Shape> {
        Box::new(self.clone())
    }

    fn scale_dyn(&self, scale: Vector, _subdivisions: u32) -> Option<Box<dyn Shape>> {
        Some(Box::new(Self::new(self.hull.clone().scaled(scale)?)))
    }

    fn mass_properties(&self, density: Real) -> MassProperties {
        self.hull.mass_properties(density)
    }

    fn is_convex(&self) -> bool {
        true
    }

    fn shape_type(&self) -> ShapeType {
        ShapeType::Custom
    }

    fn as_typed_shape(&self) -> TypedShape<'_> {
        TypedShape::Custom(self)
    }

    fn ccd_thickness(&self) -> Real {
        self.hull.ccd_thickness()
    }

    fn ccd_angular_thickness(&self) -> Real {
        self.hull.ccd_angular_thickness()
    }

    fn as_support_map(&self) -> Option<&dyn SupportMap> {
        Some(self as &dyn SupportMap)
    }

    fn as_polygonal_feature_map(&self) -> Option<(&dyn PolygonalFeatureMap, Real)> {
        Some((self as &dyn PolygonalFeatureMap, 0.0))
    }

    fn feature_normal_at_point(
        &self,
        subshape: parry3d_f64::shape::SubShapeId,
        feature: FeatureId,
        point: Vector,
    ) -> Option<Vector> {
        self.hull.feature_normal_at_point(subshape, feature, point)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::math::Pose;
    use parry3d_f64::shape::Triangle;

    /// Points on a lumpy closed surface round the origin (a hull of hundreds of vertices,
    /// as a scanned link's), seeded.
    fn cloud(seed: u64, n: usize) -> Vec<Vector> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let v =
                    Vector::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let r = 0.02 + 0.005 * rng.random_range(0.0..1.0);
                let v = v.normalize() * r;
                Vector::new(v.x * 2.5, v.y, v.z * 0.6)
            })
            .collect()
    }

    /// The climbs start from the cube's 6 face, 12 edge and 8 corner directions, every
    /// nonzero vector of {−1, 0, 1}³ once, and a climb along one of them ends at the
    /// vertex found for it by a scan.
    #[test]
    fn the_starts_are_the_cubes_26_directions() {
        let mut want = Vec::new();
        for x in [-1.0, 0.0, 1.0] {
            for y in [-1.0, 0.0, 1.0] {
                for z in [-1.0, 0.0, 1.0] {
                    if [x, y, z] != [0.0; 3] {
                        want.push([z, y, x]);
                    }
                }
            }
        }
        let mut got = STARTS.to_vec();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        want.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got, want);
        let hull = ClimbingHull::new(ConvexPolyhedron::from_convex_hull(&cloud(3, 400)).unwrap());
        for (d, &v) in hull.directions.iter().zip(&hull.starts) {
            assert_eq!(hull.climb(*d), v as usize, "{d:?}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// The climb's support value equals the full scan's (parry's own support point).
        #[test]
        fn climbing_finds_the_scans_support_value(
            seed in 0u64..1000,
            n in 4usize..800,
            dir in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        ) {
            let hull = ConvexPolyhedron::from_convex_hull(&cloud(seed, n)).unwrap();
            let climbing = ClimbingHull::new(hull.clone());
            let d = Vector::new(dir.0, dir.1, dir.2);
            let (a, b) = (climbing.local_support_point(d).dot(d), hull.local_support_point(d).dot(d));
            proptest::prop_assert!((a - b).abs() <= 1e-15 * b.abs().max(1e-3), "{a} against {b}");
        }

        /// When a face bounds a triangle's push-out within `floor`, the triangle's
        /// penetration depth (the certified lower bound of `depth::penetration`) is within
        /// it too.
        #[test]
        fn a_shallow_triangle_sinks_no_deeper_than_the_floor(
            seed in 0u64..1000,
            corner in (-0.04..0.04f64, -0.03..0.03f64, -0.02..0.02f64),
            edges in ((-0.01..0.01f64, -0.01..0.01f64, -0.01..0.01f64), (-0.01..0.01f64, -0.01..0.01f64, -0.01..0.01f64)),
            floor in 0.0..0.005f64,
        ) {
            let hull = ClimbingHull::new(ConvexPolyhedron::from_convex_hull(&cloud(seed, 400)).unwrap());
            let a = Vector::new(corner.0, corner.1, corner.2);
            let b = a + Vector::new(edges.0.0, edges.0.1, edges.0.2);
            let c = a + Vector::new(edges.1.0, edges.1.1, edges.1.2);
            let mut hint = 0;
            if hull.shallow(&[a, b, c], floor, &mut hint) {
                let triangle = Triangle::new(a, b, c);
                let depth = crate::depth::penetration(&triangle, &Pose::IDENTITY, &hull, &Pose::IDENTITY)
                    .map_or(0.0, |hit| hit.lower);
                proptest::prop_assert!(depth <= floor + 1e-9, "depth {depth} beyond {floor}");
            }
        }
    }

    /// A zero direction (every vertex a maximiser) and a NaN one (every comparison false)
    /// end the climb at once on a hull vertex: no endless loop, no index out of range.
    #[test]
    fn a_zero_or_nan_direction_gives_a_hull_vertex() {
        let hull = ConvexPolyhedron::from_convex_hull(&cloud(1, 100)).unwrap();
        let climbing = ClimbingHull::new(hull.clone());
        for dir in [Vector::ZERO, Vector::new(f64::NAN, 1.0, 0.0), Vector::splat(f64::NAN)] {
            let p = climbing.local_support_point(dir);
            assert!(hull.points().contains(&p), "{dir:?}: {p:?}");
        }
    }
}
