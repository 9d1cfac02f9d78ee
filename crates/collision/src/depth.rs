//! The penetration depth of two convex shapes, bracketed.
//!
//! Parry's contact query finds the depth by EPA, which can stop early: for a cube's
//! corner in a box's face, one scene gave 1.41 mm where the depth is 1.73 mm, and the same
//! scene moved by 1 m gave the right value (`docs/testing.md`, twenty-sixth session). An
//! early stop is a depth too small, so a link could pass the collision stage while it
//! sinks beyond its tolerance. Here the depth is computed as the quality measure computes
//! Q, in three dimensions: the depth of `a` in `b` is the distance from the origin to the
//! boundary of their Minkowski difference `b − a`, the smallest support value
//! `h(u) = h_b(u) + h_a(−u)` over unit directions `u`; the hull of support points of
//! `b − a` gives a lower bound (its nearest facet), every support value an upper bound,
//! and the loop refines the nearest facet until they meet.

use hull::{ConvexHull, HullConfig, Insertion};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SupportMap;

/// How closely (m) [`penetration`] brackets a depth before it stops.
pub const DEPTH_TOLERANCE: f64 = 1e-10;

/// How much deeper (m) than the deepest point found so far a triangle must sink to
/// replace it: twice [`DEPTH_TOLERANCE`]. A bound that puts a triangle no deeper than a
/// depth (a check skips it) leaves its bracketed depth (a report's) at most
/// [`DEPTH_TOLERANCE`] and rounding above it, so check and report take the same triangle.
pub const DEEPER_BY: f64 = 2.0 * DEPTH_TOLERANCE;

/// The most support queries of one depth after the starting six. A polytope pair's
/// bracket closes in finitely many (its support points are vertices); every case of the
/// cylinder test below converges within it.
const MAX_QUERIES: usize = 100;

/// How deep two convex shapes overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Penetration {
    /// The depth (m): the smallest support value found, an upper bound on the true depth,
    /// within [`DEPTH_TOLERANCE`] of it unless `converged` is false.
    pub depth: f64,
    /// A lower bound (m) on the depth (`-inf` while the hull did not hold the origin).
    pub lower: f64,
    /// The direction `u` of `depth`: moving `a` by `depth · u` separates the shapes.
    pub normal: Vector,
    /// A point of `a` where the two overlap: EPA's witness, the convex combination of
    /// `a`'s support points at a facet's vertices with the barycentric coordinates of the
    /// origin's foot on the nearest facet's plane, in the facet (of those coplanar with
    /// the nearest) that holds the foot; or `a`'s support point along `−normal` (a
    /// vertex, for a triangle) when the hull was refused.
    pub point: Vector,
    /// Whether the bounds met within [`DEPTH_TOLERANCE`].
    pub converged: bool,
}

/// The penetration depth of `a` at `pose_a` in `b` at `pose_b`, or `None` when some
/// direction separates them (a support value of their difference at most 0, that is,
/// touching or apart, or NaN, which the checker's finite poses and validated shapes do
/// not give).
pub(crate) fn penetration(a: &dyn SupportMap, pose_a: &Pose, b: &dyn SupportMap, pose_b: &Pose) -> Option<Penetration> {
    // A support point of `b − a` along `u`, its value, and the point of `a`.
    let support = |u: Vector| {
        let (pa, pb) = (a.support_point(pose_a, -u), b.support_point(pose_b, u));
        (pb - pa, (pb - pa).dot(u), pa)
    };
    let mut best = (f64::INFINITY, Vector::X, Vector::ZERO);
    let mut points = Vec::with_capacity(MAX_QUERIES + 6);
    // `a`'s part of each hull point, by the hull's point index.
    let mut of_a = Vec::with_capacity(MAX_QUERIES + 6);
    for u in [Vector::X, -Vector::X, Vector::Y, -Vector::Y, Vector::Z, -Vector::Z] {
        let (p, h, pa) = support(u);
        if h.is_nan() || h <= 0.0 {
            return None;
        }
        if h < best.0 {
            best = (h, u, pa);
        }
        points.push(p.to_array());
        of_a.push(pa);
    }
    let done = |best: (f64, Vector, Vector), lower: f64, converged: bool| {
        Some(Penetration { depth: best.0, lower, normal: best.1, point: best.2, converged })
    };
    // Six support points along the axes span space unless `b − a` is flat, which a
    // positive support value in every axis direction rules out; a hull refused for
    // rounding keeps the axes' smallest value, an upper bound.
    let Ok(mut hull) = ConvexHull::<3>::new(&points, HullConfig::default()) else {
        return done(best, f64::NEG_INFINITY, false);
    };
    let mut lower = f64::NEG_INFINITY;
    // The witness on `a` of the hull's nearest facet, with `best`'s depth and direction.
    // A face of the hull may be cut into several coplanar facets, and the foot of the
    // origin on its plane lies in one of them: the one where its barycentric coordinates
    // are least negative.
    let witness = |hull: &ConvexHull<3>, of_a: &[Vector], best: (f64, Vector, Vector)| {
        let nearest = hull.nearest_facet();
        let n = Vector::from_array(*nearest.normal);
        let foot = n * nearest.offset;
        let coplanar = hull.facets().filter(|f| {
            Vector::from_array(*f.normal).dot(n) > 1.0 - 1e-9
                && (f.offset - nearest.offset).abs() <= hull.offset_slack()
        });
        let holding = coplanar
            .filter_map(|f| {
                let [p, q, r] = f.vertices.map(|v| Vector::from_array(hull.points()[v as usize]));
                barycentric(foot, p, q, r).map(|w| (w, f.vertices))
            })
            .max_by(|a, b| {
                a.0.iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min)
                    .total_cmp(&b.0.iter().copied().fold(f64::INFINITY, f64::min))
            });
        let point = holding.map_or(best.2, |(w, vertices)| {
            let w = clamped(w);
            let [i, j, k] = vertices.map(|v| of_a[v as usize]);
            i * w[0] + j * w[1] + k * w[2]
        });
        (best.0, best.1, point)
    };
    for _ in 0..MAX_QUERIES {
        let facet = hull.nearest_facet();
        let u = Vector::from_array(*facet.normal);
        // The hull's facets are in the support points' convex hull, which lies in `b − a`:
        // once the origin is inside, the nearest facet's offset (less its rounding) is
        // no farther than the boundary of `b − a`.
        if facet.offset > hull.offset_slack() {
            lower = lower.max(facet.offset - hull.offset_slack());
        }
        let (p, h, pa) = support(u);
        if h.is_nan() || h <= 0.0 {
            return None;
        }
        if h < best.0 {
            best = (h, u, pa);
        }
        if best.0 - lower <= DEPTH_TOLERANCE {
            return done(witness(&hull, &of_a, best), lower, true);
        }
        match hull.add_point(p.to_array()) {
            Ok(Insertion::Added { .. }) => of_a.push(pa),
            // Within the hull's tolerance of the facet: no nearer facet can be found.
            Ok(Insertion::Inside) | Err(_) => {
                return done(witness(&hull, &of_a, best), lower, best.0 - lower <= DEPTH_TOLERANCE);
            }
        }
    }
    done(witness(&hull, &of_a, best), lower, false)
}

/// The barycentric coordinates of `x` (projected on the plane of `p`, `q`, `r`) in that
/// triangle; `None` for a triangle without area.
fn barycentric(x: Vector, p: Vector, q: Vector, r: Vector) -> Option<[f64; 3]> {
    let (e, f, g) = (q - p, r - p, x - p);
    let (ee, ef, ff, ge, gf) = (e.dot(e), e.dot(f), f.dot(f), g.dot(e), g.dot(f));
    let det = ee * ff - ef * ef;
    if det.is_nan() || det <= 1e-12 * ee * ff {
        return None;
    }
    let (v, w) = ((ff * ge - ef * gf) / det, (ee * gf - ef * ge) / det);
    Some([1.0 - v - w, v, w])
}

/// Barycentric coordinates moved into the triangle: negative ones to 0, then scaled to
/// sum to 1.
fn clamped(w: [f64; 3]) -> [f64; 3] {
    let w = w.map(|x| x.max(0.0));
    let sum = w[0] + w[1] + w[2];
    if sum > 0.0 { w.map(|x| x / sum) } else { [1.0 / 3.0; 3] }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::math::Rotation;
    use parry3d_f64::query::PointQuery;
    use parry3d_f64::shape::{Cuboid, Cylinder, Triangle};

    /// The penetration depth of two convex polytopes by separating axes: the smallest
    /// overlap over their face normals and the cross products of their edges, which is
    /// exact for polytopes (the reference, independent of the hull).
    fn separating_axes(a: &[Vector], b: &[Vector], normals: &[Vector], edges_a: &[Vector], edges_b: &[Vector]) -> f64 {
        let span = |points: &[Vector], u: Vector| {
            points
                .iter()
                .map(|p| p.dot(u))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
        };
        let mut axes: Vec<Vector> = normals.to_vec();
        for ea in edges_a {
            axes.extend(edges_b.iter().filter_map(|eb| ea.cross(*eb).try_normalize()));
        }
        axes.iter()
            .map(|&u| {
                let ((lo_a, hi_a), (lo_b, hi_b)) = (span(a, u), span(b, u));
                (hi_b - lo_a).min(hi_a - lo_b)
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn triangle_parts(t: &Triangle) -> (Vec<Vector>, Vec<Vector>, Vector) {
        (vec![t.a, t.b, t.c], vec![t.b - t.a, t.c - t.b, t.a - t.c], (t.b - t.a).cross(t.c - t.a))
    }

    fn placed(turn: (f64, f64, f64), place: (f64, f64, f64)) -> Pose {
        Pose::from_parts(
            Vector::new(place.0, place.1, place.2),
            Rotation::from_scaled_axis(Vector::new(turn.0, turn.1, turn.2)),
        )
    }

    /// The point is where the two overlap: under a box pressed 2 mm into a 2 m triangle,
    /// or into a sliver 9 cm long (a cylinder's side, as the collision bench has it), not
    /// at one of the triangle's far corners, though the hull's nearest face is cut into
    /// several facets.
    #[test]
    fn the_point_is_under_the_box() {
        let wide = Triangle::new(Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, -1.0, 0.0), Vector::new(0.0, 1.0, 0.0));
        let sliver = Triangle::new(
            Vector::new(0.29, -0.245, 0.0),
            Vector::new(0.31, -0.245, 0.0),
            Vector::new(0.3, -0.155, 0.0),
        );
        let cuboid = Cuboid::new(Vector::new(0.01, 0.005, 0.01));
        for triangle in [wide, sliver] {
            for y in [-0.225, -0.2, -0.18] {
                let at = Pose::from_translation(Vector::new(0.3, y, 0.01 - 0.002));
                let hit = penetration(&triangle, &Pose::IDENTITY, &cuboid, &at).unwrap();
                assert!((hit.depth - 0.002).abs() < 1e-12, "{hit:?}");
                assert!((hit.normal - Vector::NEG_Z).length() < 1e-9, "{hit:?}");
                let p = hit.point;
                let under = (p.x - 0.3).abs() <= 0.01 + 1e-12 && (p.y - y).abs() <= 0.005 + 1e-12;
                assert!(under && p.z.abs() < 1e-12, "y {y}: {p:?}");
            }
        }
    }

    /// Apart along an axis or along a diagonal, or just touching, two shapes have no depth.
    #[test]
    fn shapes_apart_have_no_depth() {
        let triangle =
            Triangle::new(Vector::new(0.0, 0.0, 0.0), Vector::new(0.01, 0.0, 0.0), Vector::new(0.0, 0.01, 0.0));
        let cuboid = Cuboid::new(Vector::splat(0.005));
        let turn = Rotation::from_rotation_arc(Vector::Z, Vector::ONE.normalize());
        for (at, apart) in [
            (Pose::from_translation(Vector::new(0.002, 0.002, 0.015)), true),
            (Pose::from_translation(Vector::new(0.002, 0.002, 0.005)), true),
            (Pose::from_translation(Vector::new(0.002, 0.002, 0.0049)), false),
            (Pose::from_parts(Vector::new(0.02, 0.02, 0.02), turn), true),
            (Pose::from_parts(Vector::new(-0.004, -0.004, 0.004), turn), false),
        ] {
            let hit = penetration(&triangle, &Pose::IDENTITY, &cuboid, &at);
            assert_eq!(hit.is_none(), apart, "{at:?}: {hit:?}");
            assert!(hit.is_none_or(|h| h.depth > 0.0 && h.converged), "{hit:?}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// A triangle against a box, anywhere within 1 m: the bracketed depth is the depth
        /// by separating axes (13 of them), and `None` exactly when those find a gap.
        #[test]
        fn a_box_and_a_triangle_overlap_by_their_separating_axes(
            corners in proptest::collection::vec((-0.02..0.02f64, -0.02..0.02f64, -0.02..0.02f64), 3),
            half in (0.001..0.03f64, 0.001..0.03f64, 0.001..0.03f64),
            turn in (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64),
            place in (-0.02..0.02f64, -0.02..0.02f64, -0.02..0.02f64),
            shift in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        ) {
            let shift = Vector::new(shift.0, shift.1, shift.2);
            let [a, b, c] = [0, 1, 2].map(|i| Vector::new(corners[i].0, corners[i].1, corners[i].2) + shift);
            let triangle = Triangle::new(a, b, c);
            proptest::prop_assume!((b - a).cross(c - a).length() > 1e-8);
            let cuboid = Cuboid::new(Vector::new(half.0, half.1, half.2));
            let mut at = placed(turn, place);
            at.translation += shift;
            let axes = [Vector::X, Vector::Y, Vector::Z].map(|e| at.rotation * e);
            let corners_b: Vec<Vector> = (0..8)
                .map(|i| {
                    let s = |bit: usize, h: f64| if i & bit == 0 { -h } else { h };
                    at * Vector::new(s(1, half.0), s(2, half.1), s(4, half.2))
                })
                .collect();
            let (corners_a, edges_a, normal_a) = triangle_parts(&triangle);
            let mut normals = vec![normal_a.normalize()];
            normals.extend(axes);
            let reference = separating_axes(&corners_a, &corners_b, &normals, &edges_a, &axes);
            let found = penetration(&triangle, &Pose::IDENTITY, &cuboid, &at);
            proptest::prop_assume!(reference.abs() > 1e-9);
            match found {
                None => proptest::prop_assert!(reference < 0.0, "separated, but the axes overlap by {}", reference),
                Some(hit) => {
                    proptest::prop_assert!(hit.converged);
                    proptest::prop_assert!((hit.depth - reference).abs() < 1e-9, "{} against {}", hit.depth, reference);
                    proptest::prop_assert!(hit.lower <= hit.depth && hit.depth - hit.lower <= DEPTH_TOLERANCE);
                    // Moved by the depth along the normal (and a hair more), the triangle is clear.
                    let moved = Pose::from_translation(hit.normal * (hit.depth + 1e-9));
                    proptest::prop_assert!(penetration(&triangle, &moved, &cuboid, &at).is_none());
                    // The point is on the triangle, and the depth along the normal from it
                    // reaches the box (EPA's witness pair).
                    let on_triangle = triangle.distance_to_local_point(hit.point, true);
                    let reached = cuboid.distance_to_point(&at, hit.point + hit.normal * hit.depth, true);
                    proptest::prop_assert!(on_triangle < 1e-9 && reached < 1e-9, "{} {}: {:?}", on_triangle, reached, hit);
                }
            }
        }

        /// A triangle against a cylinder: the depth lies between that of an inscribed
        /// 128-sided prism (by separating axes; a smaller shape sinks less) and the
        /// smallest overlap over 4,000 directions (each an upper bound).
        #[test]
        fn a_cylinder_and_a_triangle_overlap_between_a_prism_and_sampled_directions(
            corners in proptest::collection::vec((-0.02..0.02f64, -0.02..0.02f64, -0.02..0.02f64), 3),
            size in (0.002..0.03f64, 0.002..0.03f64),
            turn in (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64),
            place in (-0.01..0.01f64, -0.01..0.01f64, -0.01..0.01f64),
        ) {
            let [a, b, c] = [0, 1, 2].map(|i| Vector::new(corners[i].0, corners[i].1, corners[i].2));
            let triangle = Triangle::new(a, b, c);
            proptest::prop_assume!((b - a).cross(c - a).length() > 1e-8);
            let (half, radius) = size;
            let cylinder = Cylinder::new(half, radius);
            let at = placed(turn, place);
            let found = penetration(&triangle, &Pose::IDENTITY, &cylinder, &at);
            // The prism: parry's cylinders stand along y.
            let n = 128;
            let angle = |k: usize| std::f64::consts::TAU * k as f64 / n as f64;
            let rim = |k: usize, y: f64| at * Vector::new(radius * angle(k).cos(), y, radius * angle(k).sin());
            let prism: Vec<Vector> = (0..n).flat_map(|k| [rim(k, -half), rim(k, half)]).collect();
            let (corners_a, edges_a, normal_a) = triangle_parts(&triangle);
            let mut normals = vec![normal_a.normalize(), at.rotation * Vector::Y];
            normals.extend((0..n).map(|k| at.rotation * Vector::new((angle(k) + angle(1) / 2.0).cos(), 0.0, (angle(k) + angle(1) / 2.0).sin())));
            let mut edges_b = vec![at.rotation * Vector::Y];
            edges_b.extend((0..n).map(|k| rim(k + 1, half) - rim(k, half)));
            let inscribed = separating_axes(&corners_a, &prism, &normals, &edges_a, &edges_b);
            let sampled = (0..4000)
                .map(|i| {
                    // A Fibonacci sphere of directions.
                    let z = 1.0 - (2.0 * i as f64 + 1.0) / 4000.0;
                    let phi = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
                    let r = (1.0 - z * z).sqrt();
                    let u = Vector::new(r * phi.cos(), r * phi.sin(), z);
                    cylinder.support_point(&at, u).dot(u) - triangle.support_point(&Pose::IDENTITY, -u).dot(u)
                })
                .fold(f64::INFINITY, f64::min);
            match found {
                None => proptest::prop_assert!(inscribed < 1e-9, "separated, but the prism overlaps by {}", inscribed),
                Some(hit) => {
                    proptest::prop_assert!(hit.converged);
                    proptest::prop_assert!(hit.depth >= inscribed - 1e-9, "{} below the prism's {}", hit.depth, inscribed);
                    proptest::prop_assert!(hit.depth <= sampled + 1e-12, "{} above the sampled {}", hit.depth, sampled);
                }
            }
        }
    }
}
