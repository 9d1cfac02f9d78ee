use super::*;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cube<const D: usize>() -> Vec<[f64; D]> {
    (0..1usize << D).map(|m| std::array::from_fn(|k| if m >> k & 1 == 1 { 1.0 } else { -1.0 })).collect()
}

fn cross<const D: usize>() -> Vec<[f64; D]> {
    (0..2 * D)
        .map(|i| std::array::from_fn(|k| if k == i / 2 { if i % 2 == 0 { 1.0 } else { -1.0 } } else { 0.0 }))
        .collect()
}

fn simplex<const D: usize>() -> Vec<[f64; D]> {
    // The origin and the unit vectors, shifted so the origin is inside.
    (0..=D).map(|i| std::array::from_fn(|k| if k + 1 == i { 1.0 } else { 0.0 } - 0.1)).collect()
}

/// One row: a polytope's vertex count, hyperplane count, and (for simplicial
/// polytopes) its triangulated facet count.
fn check<const D: usize>(
    name: &str,
    points: Vec<[f64; D]>,
    vertices: usize,
    hyperplanes: usize,
    facets: Option<usize>,
) {
    let hull = ConvexHull::<D>::new(&points, HullConfig::default()).unwrap();
    hull.validate(true).unwrap_or_else(|e| panic!("{name} {D}D: {e}"));
    assert_eq!(hull.n_vertices(), vertices, "{name} {D}D vertices");
    assert_eq!(hull.distinct_hyperplanes(1e-9), hyperplanes, "{name} {D}D hyperplanes");
    if let Some(n) = facets {
        assert_eq!(hull.n_facets(), n, "{name} {D}D facets");
    }
}

#[test]
fn face_counts_of_regular_polytopes() {
    check::<3>("simplex", simplex(), 4, 4, Some(4));
    check::<4>("simplex", simplex(), 5, 5, Some(5));
    check::<5>("simplex", simplex(), 6, 6, Some(6));
    check::<6>("simplex", simplex(), 7, 7, Some(7));
    check::<3>("cube", cube(), 8, 6, None);
    check::<4>("cube", cube(), 16, 8, None);
    check::<5>("cube", cube(), 32, 10, None);
    check::<6>("cube", cube(), 64, 12, None);
    check::<3>("cross", cross(), 6, 8, Some(8));
    check::<4>("cross", cross(), 8, 16, Some(16));
    check::<5>("cross", cross(), 10, 32, Some(32));
    check::<6>("cross", cross(), 12, 64, Some(64));
}

#[test]
fn cube_with_interior_and_face_points() {
    // Points on faces and inside the cube must not become vertices.
    let mut points = cube::<4>();
    points.push([0.0; 4]);
    points.push([1.0, 0.0, 0.0, 0.0]);
    points.push([1.0, 1.0, 0.0, 0.0]);
    points.push([0.3, -0.2, 0.1, 0.5]);
    let hull = ConvexHull::<4>::new(&points, HullConfig::default()).unwrap();
    hull.validate(true).unwrap();
    assert_eq!(hull.distinct_hyperplanes(1e-9), 8);
    // Face points may be vertices of the triangulation, but the origin is never one.
    assert!(hull.facets().all(|f| !f.vertices.contains(&16)));
}

/// Brute force: every D-subset whose hyperplane has all points on one side spans a
/// facet. Counts distinct hyperplanes, for points in general position.
fn brute_force_facets<const D: usize>(points: &[[f64; D]]) -> usize {
    let n = points.len();
    let mut planes: Vec<([f64; D], f64)> = Vec::new();
    let mut idx: Vec<usize> = (0..D).collect();
    loop {
        let mut m = [[0.0; D]; D];
        for r in 0..D - 1 {
            for c in 0..D {
                m[r][c] = points[idx[r + 1]][c] - points[idx[0]][c];
            }
        }
        if let Some(normal) = null_vector(&mut m, 1e-12) {
            let b = dot(&normal, &points[idx[0]]);
            let side: Vec<f64> = points.iter().map(|p| dot(&normal, p) - b).collect();
            let (pos, neg) = (side.iter().any(|&s| s > 1e-9), side.iter().any(|&s| s < -1e-9));
            if pos != neg {
                let (nn, bb) = if pos { (normal.map(|x| -x), -b) } else { (normal, b) };
                if !planes.iter().any(|(q, c)| dot(q, &nn) > 1.0 - 1e-9 && (c - bb).abs() < 1e-9) {
                    planes.push((nn, bb));
                }
            }
        }
        // Next combination.
        let mut i = D;
        loop {
            if i == 0 {
                return planes.len();
            }
            i -= 1;
            if idx[i] < n - D + i {
                idx[i] += 1;
                for j in i + 1..D {
                    idx[j] = idx[j - 1] + 1;
                }
                break;
            }
        }
    }
}

fn random_points<const D: usize>(rng: &mut ChaCha8Rng, n: usize) -> Vec<[f64; D]> {
    (0..n).map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0))).collect()
}

#[test]
fn facet_counts_match_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let p3 = random_points::<3>(&mut rng, 12);
        assert_eq!(
            ConvexHull::new(&p3, HullConfig::default()).unwrap().distinct_hyperplanes(1e-9),
            brute_force_facets(&p3)
        );
        let p4 = random_points::<4>(&mut rng, 11);
        assert_eq!(ConvexHull::new(&p4, HullConfig::default()).unwrap().n_facets(), brute_force_facets(&p4));
        let p6 = random_points::<6>(&mut rng, 10);
        assert_eq!(ConvexHull::new(&p6, HullConfig::default()).unwrap().n_facets(), brute_force_facets(&p6));
    }
}

#[test]
fn a_hull_past_its_facet_budget_is_a_typed_error() {
    // 200 random 6-D points have a few thousand facets (counted here, with the default
    // budget); a budget of half that stops the build, and a point that an incremental
    // hull at its budget would need leaves the hull as it was.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let points = random_points::<6>(&mut rng, 200);
    let full = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap().n_facets();
    assert!(full > 1000, "{full}");
    let tight = HullConfig { max_facets: full / 2, ..HullConfig::default() };
    assert_eq!(ConvexHull::<6>::new(&points, tight).unwrap_err(), HullError::TooManyFacets { limit: full / 2 });
    let mut inc = ConvexHull::<6>::new(&points[..7], HullConfig { max_facets: 7, ..HullConfig::default() }).unwrap();
    let before = (inc.n_facets(), inc.points().len());
    let far = [10.0; 6];
    assert_eq!(inc.add_point(far).unwrap_err(), HullError::TooManyFacets { limit: 7 });
    assert_eq!((inc.n_facets(), inc.points().len()), before);
    inc.validate(true).unwrap();
    // A point inside needs no facets and is not refused.
    assert_eq!(inc.add_point(inc.points()[0]).unwrap(), Insertion::Inside);
}

#[test]
fn incremental_equals_batch() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let points = random_points::<6>(&mut rng, 200);
    let batch = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    let mut inc = ConvexHull::<6>::new(&points[..7], HullConfig::default()).unwrap();
    for p in &points[7..] {
        inc.add_point(*p).unwrap();
    }
    inc.validate(true).unwrap();
    assert_eq!(inc.n_facets(), batch.n_facets());
    assert_eq!(inc.n_vertices(), batch.n_vertices());
    let mut a: Vec<f64> = batch.facets().map(|f| f.offset).collect();
    let mut b: Vec<f64> = inc.facets().map(|f| f.offset).collect();
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9);
    }
}

#[test]
fn nearest_facet_is_the_minimum_offset() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let points = random_points::<6>(&mut rng, 60);
    let mut hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    for _ in 0..40 {
        let min = hull.facets().map(|f| f.offset).fold(f64::INFINITY, f64::min);
        assert_eq!(hull.nearest_facet().offset, min);
        assert_eq!(hull.limiting_facet().1, min);
        let p: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
        hull.add_point(p).unwrap();
    }
}

#[test]
fn limiting_facet_scales_the_ball_about_its_centre() {
    // Brute force over the facets: the smallest b / (1 + n·c), before and after the
    // centre is set and while the hull grows.
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let points = random_points::<6>(&mut rng, 40);
    let mut hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    let c = [0.3, -0.2, 0.1, 0.0, 0.25, -0.1];
    hull.set_ball_center(c).unwrap();
    let score = |f: &FacetRef<'_, 6>| f.offset / (1.0 + f.normal.iter().zip(&c).map(|(a, b)| a * b).sum::<f64>());
    for _ in 0..30 {
        let brute = hull.facets().map(|f| score(&f)).min_by(|a, b| a.total_cmp(b)).unwrap();
        let (f, k) = hull.limiting_facet();
        // The hull sums its dot products in another order: equal to rounding.
        assert!((k - brute).abs() <= 1e-14 * brute.abs(), "{k} against {brute}");
        assert!(
            (score(&f) - brute).abs() <= 1e-14 * brute.abs(),
            "the facet's own score {} against {brute}",
            score(&f)
        );
        let p: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
        hull.add_point(p).unwrap();
    }
}

#[test]
fn limiting_facet_scales_an_ellipsoid() {
    // An ellipsoid c + diag(a)·B with semi-axes 10⁻³ to 10³ apart: the limiting value
    // k is the brute-force minimum of b / (‖a∘n‖ + n·c), and, independently of that
    // formula, every sampled point of k·E is inside the hull while the point of 1.001·k·E
    // that touches the limiting facet is outside.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let points = random_points::<6>(&mut rng, 40);
    let mut hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    let a = [1.0, 1e-3, 0.5, 1e3, 2.0, 1e-2];
    let c = [0.1e0, -0.2e-3, 0.05, 0.3e3, 0.0, -0.4e-2];
    hull.set_ellipsoid(c, a).unwrap();
    let width = |n: &[f64; 6]| (0..6).map(|i| (a[i] * n[i]).powi(2)).sum::<f64>().sqrt();
    let score = |f: &FacetRef<'_, 6>| f.offset / (width(f.normal) + (0..6).map(|i| f.normal[i] * c[i]).sum::<f64>());
    for step in 0..20 {
        let brute = hull.facets().map(|f| score(&f)).min_by(|x, y| x.total_cmp(y)).unwrap();
        let (f, k) = hull.limiting_facet();
        assert!((k - brute).abs() <= 1e-12 * brute.abs(), "step {step}: {k} against {brute}");
        let point = |s: f64, z: &[f64; 6]| -> [f64; 6] { std::array::from_fn(|i| s * (c[i] + a[i] * z[i])) };
        for _ in 0..200 {
            let z: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let norm = z.iter().map(|x| x * x).sum::<f64>().sqrt();
            let x = point(k, &z.map(|x| x / norm));
            assert!(hull.max_violation(&x) <= 1e-12, "step {step}: {:e}", hull.max_violation(&x));
        }
        let w = width(f.normal);
        let touch: [f64; 6] = std::array::from_fn(|i| a[i] * f.normal[i] / w);
        assert!(hull.max_violation(&point(1.001 * k, &touch)) > 0.0, "step {step}");
        let p: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
        hull.add_point(p).unwrap();
    }
}

#[test]
fn a_bad_ball_is_a_typed_error_and_changes_nothing() {
    // Non-finite centres, semi-axes that are not positive and finite, and centres that
    // leave the origin outside are refused with the value named; the scale in force
    // before (here an off-centre ball) stays in force.
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let points = random_points::<6>(&mut rng, 30);
    let mut hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    hull.set_ball_center([0.2, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    let before = hull.limiting_facet().1;
    let mut c = [0.0; 6];
    c[2] = f64::NAN;
    let results = [
        (hull.set_ball_center(c), f64::NAN),
        (hull.set_ball_center([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), 1.0),
        (hull.set_ellipsoid([0.0; 6], [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]), 0.0),
        (hull.set_ellipsoid([0.0; 6], [1.0, 1.0, 1.0, -2.0, 1.0, 1.0]), -2.0),
        (hull.set_ellipsoid([0.0; 6], [1.0, f64::INFINITY, 1.0, 1.0, 1.0, 1.0]), f64::INFINITY),
        (hull.set_ellipsoid([0.0, 0.0, 0.0, 3.0, 0.0, 0.0], [1.0, 1.0, 1.0, 2.0, 1.0, 1.0]), 1.5),
    ];
    for (i, (r, value)) in results.into_iter().enumerate() {
        let Err(HullError::BadBall { value: got, .. }) = r else { panic!("case {i}: {r:?}") };
        assert!(got == value || (got.is_nan() && value.is_nan()), "case {i}: {got} against {value}");
        assert!(!r.unwrap_err().to_string().is_empty());
    }
    assert_eq!(hull.limiting_facet().1, before);
}

#[test]
fn a_horizon_of_many_vertices_is_linked_by_walking() {
    // A point far above a dense sphere sees more than 64 horizon vertices: the hash
    // linking hands over to the walk, and the hull stays valid.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut points: Vec<[f64; 3]> = (0..4000)
        .map(|_| {
            let (a, z): (f64, f64) = (rng.random_range(0.0..std::f64::consts::TAU), rng.random_range(-1.0..1.0));
            let r = (1.0 - z * z).sqrt();
            [r * a.cos(), r * a.sin(), z]
        })
        .collect();
    points.push([0.0, 0.0, -3.0]);
    let mut hull = ConvexHull::<3>::new(&points, HullConfig::default()).unwrap();
    let Insertion::Added { new_facets } = hull.add_point([0.0, 0.0, 3.0]).unwrap() else { panic!("outside") };
    hull.validate(true).unwrap();
    assert!(new_facets > 64, "horizon of {new_facets} ridges");
    // And the batch build from the same points agrees.
    points.push([0.0, 0.0, 3.0]);
    let batch = ConvexHull::<3>::new(&points, HullConfig::default()).unwrap();
    assert_eq!(batch.n_facets(), hull.n_facets());
}

fn check_error<const D: usize>(points: &[[f64; D]], expected: HullError) {
    assert_eq!(ConvexHull::<D>::new(points, HullConfig::default()).unwrap_err(), expected);
}

#[test]
fn degenerate_inputs() {
    // Coplanar points in 3-D.
    check_error::<3>(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.5, 0.2, 0.0]],
        HullError::LowerDimensional { affine_dim: 2, dim: 3 },
    );
    // Collinear points.
    check_error::<3>(&[[0.0; 3], [1.0; 3], [2.0; 3], [3.0; 3]], HullError::LowerDimensional { affine_dim: 1, dim: 3 });
    // Duplicates of one point.
    check_error::<4>(&[[0.5; 4]; 9], HullError::LowerDimensional { affine_dim: 0, dim: 4 });
    // A 6-D set that lies in a 5-D hyperplane.
    let flat: Vec<[f64; 6]> = cube::<5>().iter().map(|p| [p[0], p[1], p[2], p[3], p[4], p[0] + p[1]]).collect();
    check_error::<6>(&flat, HullError::LowerDimensional { affine_dim: 5, dim: 6 });
    check_error::<3>(&[[0.0; 3]; 3], HullError::TooFewPoints { got: 3, need: 4, dim: 3 });
    assert!(matches!(
        ConvexHull::<3>::new(&cube::<3>(), HullConfig { relative_tolerance: 0.0, ..HullConfig::default() }),
        Err(HullError::BadTolerance { .. })
    ));
}

#[test]
fn nan_equality_in_error() {
    // NaN != NaN, so check the NaN case by pattern.
    let e = ConvexHull::<3>::new(
        &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0], [0.0, 0.0, 1.0]],
        HullConfig::default(),
    );
    assert!(matches!(e, Err(HullError::NonFinite { index: 2, coordinate: 1, .. })));
    let mut hull = ConvexHull::<3>::new(&cube::<3>(), HullConfig::default()).unwrap();
    assert!(matches!(
        hull.add_point([f64::INFINITY, 0.0, 0.0]),
        Err(HullError::NonFinite { index: 8, coordinate: 0, .. })
    ));
    hull.validate(true).unwrap();
}

#[test]
fn duplicates_and_near_duplicates() {
    let mut points = cube::<6>();
    points.extend(cube::<6>());
    points.extend(cube::<6>().iter().map(|p| p.map(|x| x * (1.0 + 1e-13))));
    let hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    hull.validate(true).unwrap();
    assert_eq!(hull.distinct_hyperplanes(1e-9), 12);
    assert_eq!(hull.n_vertices(), 64);
}

#[test]
fn inside_point_leaves_hull_unchanged() {
    let mut hull = ConvexHull::<6>::new(&cross::<6>(), HullConfig::default()).unwrap();
    assert_eq!(hull.add_point([0.1; 6]), Ok(Insertion::Inside));
    assert_eq!(hull.add_point([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), Ok(Insertion::Inside));
    assert_eq!(hull.n_facets(), 64);
}

#[test]
fn affine_hull_complement() {
    let flat: Vec<[f64; 4]> = cube::<3>().iter().map(|p| [p[0], p[1], p[2], 2.0 * p[0] - p[2] + 3.0]).collect();
    let a = affine_hull(&flat, 1e-9);
    assert_eq!(a.dim(), 3);
    let normals = a.normals();
    assert_eq!(normals.len(), 1);
    let n = normals[0];
    // The normal is orthogonal to every difference of points.
    for p in &flat {
        let d: f64 = (0..4).map(|k| (p[k] - flat[0][k]) * n[k]).sum();
        assert!(d.abs() < 1e-12);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(48), ..ProptestConfig::default() })]

    /// Every input point is inside or on every facet, links are consistent and the
    /// vertices are input points.
    #[test]
    fn every_point_inside_every_facet(seed in any::<u64>(), n in 7usize..120, spread in 1e-3f64..1e3) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let points: Vec<[f64; 6]> = random_points::<6>(&mut rng, n).iter().map(|p| p.map(|x| x * spread)).collect();
        let hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
        prop_assert!(hull.validate(true).is_ok(), "{:?}", hull.validate(true));
    }

    /// Incremental growth keeps the invariants, including for points on a sphere (all
    /// vertices) and for points snapped to a grid (many coplanar).
    #[test]
    fn incremental_keeps_invariants(seed in any::<u64>(), grid in any::<bool>()) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut hull = ConvexHull::<6>::new(&cross::<6>(), HullConfig::default()).unwrap();
        for _ in 0..60 {
            let mut p: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            if grid {
                p = p.map(|x| (x * 2.0).round() / 2.0 * 1.5);
            } else {
                let n = p.iter().map(|x| x * x).sum::<f64>().sqrt();
                p = p.map(|x| 1.5 * x / n);
            }
            let before = hull.n_facets();
            match hull.add_point(p) {
                Ok(Insertion::Inside) => prop_assert_eq!(hull.n_facets(), before),
                Ok(Insertion::Added { .. }) => {}
                Err(HullError::Degenerate { .. }) => prop_assert_eq!(hull.n_facets(), before),
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
        prop_assert!(hull.validate(true).is_ok(), "{:?}", hull.validate(true));
    }
}

#[test]
fn the_visit_marks_survive_their_counter_wrapping() {
    // Facets born in the insertion before the wrap carry mark 0; the insertion that
    // wraps must not take them for visited.
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let points = random_points::<6>(&mut rng, 20);
    let mut hull = ConvexHull::<6>::new(&points, HullConfig::default()).unwrap();
    hull.epoch = u32::MAX - 3;
    for _ in 0..8 {
        let p: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
        hull.add_point(p).unwrap();
    }
    hull.validate(true).unwrap();
}

#[test]
fn the_offset_slack_bounds_every_facets_rounding() {
    // Points on an elongated 6-D ellipsoid, added one at a time as the quality algorithm
    // adds support points, so that most facets come from the pencil of their parents.
    // At every scale, no facet's offset minus the slack exceeds the smallest exact
    // `n·v / ‖n‖` over its vertices; without the slack some offsets do, by more than
    // the reference's own rounding.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut raw_exceeds = false;
    let axes = [1.0, 0.5, 0.2, 3.0, 0.05, 1.5];
    for scale in [1e-6, 1.0, 1e6] {
        let point = |rng: &mut ChaCha8Rng| -> [f64; 6] {
            let v: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            std::array::from_fn(|k| scale * axes[k] * v[k] / n)
        };
        let start: Vec<[f64; 6]> = (0..16).map(|_| point(&mut rng)).collect();
        let mut hull = ConvexHull::<6>::new(&start, HullConfig::default()).unwrap();
        for _ in 0..300 {
            hull.add_point(point(&mut rng)).unwrap();
        }
        let slack = hull.offset_slack();
        let largest = hull.points().iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        let (mut worst_raw, mut worst) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for f in hull.facets() {
            let norm = dot2(f.normal, f.normal).sqrt();
            let exact =
                f.vertices.iter().map(|&v| dot2(f.normal, &hull.points()[v as usize])).fold(f64::INFINITY, f64::min)
                    / norm;
            // The reference is itself rounded, by a few ε of the value.
            let own = 4.0 * f64::EPSILON * exact.abs();
            worst_raw = worst_raw.max(f.offset - exact - own);
            worst = worst.max(f.offset - slack - exact - own);
        }
        assert!(
            worst <= 0.0,
            "scale {scale:e}: an offset minus the slack {slack:e} exceeds the exact value by {worst:e}"
        );
        raw_exceeds |= worst_raw > 0.0;
        assert!(slack <= 1e-11 * largest, "scale {scale:e}: slack {slack:e} for coordinates up to {largest:e}");
    }
    assert!(raw_exceeds, "no offset exceeds its exact value at any scale, so the test shows nothing");
}

/// `n` random unit vectors in 6-D (uniform in the cube, normalised), squashed to
/// `thickness` along the sixth axis: a slab far thinner than it is wide.
fn slab(rng: &mut ChaCha8Rng, n: usize, thickness: f64) -> Vec<[f64; 6]> {
    (0..n)
        .map(|_| {
            let v: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            std::array::from_fn(|k| v[k] / n * if k == 5 { thickness } else { 1.0 })
        })
        .collect()
}

/// The hull of [`slab`]`(seed, 166, thickness)`: built from the first 16 points and grown
/// by the other 150 one at a time, with the insertions refused as degenerate counted
/// (each must leave the hull as it was; any other error fails the test).
fn grown_slab(seed: u64, thickness: f64) -> (ConvexHull<6>, usize) {
    grown_slab_with(seed, thickness, HullConfig::default())
}

/// [`grown_slab`] with the hull's settings `config`.
fn grown_slab_with(seed: u64, thickness: f64, config: HullConfig) -> (ConvexHull<6>, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points = slab(&mut rng, 166, thickness);
    let mut hull = ConvexHull::<6>::new(&points[..16], config).unwrap();
    let mut refused = 0;
    for p in &points[16..] {
        let facets = hull.n_facets();
        match hull.add_point(*p) {
            Ok(_) => {}
            Err(HullError::Degenerate { .. }) => {
                refused += 1;
                assert_eq!(hull.n_facets(), facets, "thickness {thickness:e}: a refused insertion changes nothing");
            }
            Err(e) => panic!("thickness {thickness:e}: {e}"),
        }
    }
    (hull, refused)
}

#[test]
fn nearly_parallel_facets_keep_their_hyperplanes_exact() {
    // Neighbouring facets of a thin slab are nearly parallel, so the pencil of two facets
    // through a new ridge cancels digits and its error bound is large: such hyperplanes
    // must be measured on their vertices or recomputed from them, so that the certified
    // slack stays at rounding size (`validate` checks each facet's bound and that every
    // ridge lies in two facets).
    for (seed, thickness) in [1e-2, 1e-3, 1e-4].into_iter().enumerate() {
        let (hull, refused) = grown_slab(5 + seed as u64, thickness);
        assert_eq!(refused, 0, "thickness {thickness:e}: every insertion goes in");
        hull.validate(true).unwrap_or_else(|e| panic!("thickness {thickness:e}: {e}"));
        let slack = hull.offset_slack();
        assert!(slack <= 1e-11, "thickness {thickness:e}: slack {slack:e}");
    }
}

/// Slabs down to 10⁻⁹ of their width. Rounding on their nearly parallel facets can
/// leave a visible region that is not a disc, whose cone over the new point puts a ridge
/// in four facets (in 2 of 20 slabs at 10⁻⁷, all 20 at 10⁻⁸). The links must still pair
/// up the facets on every ridge, so that the surface stays closed mod 2, with each
/// facet's vertices within its bound of its hyperplane: that is what the offsets'
/// certificate needs (`offset_slack`). When the walk around a sub-ridge crossed between
/// twin facets (same vertices) it took the first slot linking back rather than the one
/// across the ridge it was on; links broke (in 3 of 20 slabs at 10⁻⁸ and all 20 at
/// 10⁻⁹), and hyperplanes computed from the broken pairs went off their vertices.
#[test]
fn a_very_thin_slab_stays_closed_mod_2_with_certified_offsets() {
    let mut non_manifold = 0;
    // At 10⁻⁸ the certified radius stays positive (0.18–0.72 of the thickness over 20
    // seeds); at 10⁻⁹, with over a thousand ridges in four facets, it falls below zero
    // and certifies nothing, but the surface must still be closed.
    for (seed, thickness) in [(11, 1e-8), (0, 1e-8), (13, 1e-8), (0, 1e-9)] {
        let (hull, _) = grown_slab(seed, thickness);
        hull.validate(false).unwrap_or_else(|e| panic!("seed {seed}, thickness {thickness:e}: {e}"));
        non_manifold += hull.non_manifold_ridges();
        // The certified inner radius is at most the support of the points along any
        // direction (a ball inside their hull reaches no farther): along the slab's
        // normal and along every facet normal.
        let lower = hull.nearest_facet().offset - hull.offset_slack();
        let mut directions: Vec<[f64; 6]> = hull.facets().map(|f| *f.normal).collect();
        directions.extend([[0.0, 0.0, 0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0, 0.0, -1.0]]);
        for u in &directions {
            let support = hull.points().iter().map(|p| dot2(u, p)).fold(f64::NEG_INFINITY, f64::max);
            assert!(lower <= support, "seed {seed}, thickness {thickness:e}: {lower:e} above a support {support:e}");
        }
        assert!(thickness < 1e-8 || lower > 0.0, "seed {seed}, thickness {thickness:e}: {lower:e}");
    }
    assert!(non_manifold > 0, "no ridge lies in four facets, so the test shows nothing");
}

/// The remedy for thin inputs: a tolerance far below their thickness. With a relative
/// tolerance of 10⁻¹⁴ (against the default 10⁻¹⁰), 20 slabs each at 10⁻⁶, 10⁻⁷ and 10⁻⁸
/// had every point inside every facet to within 7·10⁻¹¹ of the thickness, no ridge in
/// four facets and no refusal.
#[test]
fn a_thin_slab_under_a_fine_tolerance_stays_convex() {
    let config = HullConfig { relative_tolerance: 1e-14, ..HullConfig::default() };
    for (seed, thickness) in [(0, 1e-6), (1, 1e-7), (2, 1e-8), (11, 1e-8)] {
        let (hull, refused) = grown_slab_with(seed, thickness, config);
        assert_eq!(refused, 0, "seed {seed}, thickness {thickness:e}");
        hull.validate(true).unwrap_or_else(|e| panic!("seed {seed}, thickness {thickness:e}: {e}"));
        assert_eq!(hull.non_manifold_ridges(), 0, "seed {seed}, thickness {thickness:e}");
    }
}

/// Open: at the default tolerance (10⁻¹⁰ of the width), on slabs thinner than about
/// 10⁻⁶ of their width, input points end up outside later facets by far more than the
/// tolerance (over 20 seeds, up to 26 tolerances at 10⁻⁶, 470 at 10⁻⁷, 290 at 10⁻⁸ and
/// 36,000 at 10⁻⁹): visibility decided within the tolerance on nearly parallel facets.
/// The surface stays closed mod 2, so the offsets' certificate holds, but the hull is
/// not convex to its tolerance there; a finer tolerance is (the test above).
#[test]
#[ignore = "open: points end up outside facets of slabs thinner than 1e-6 (docs/benchmarks.md)"]
fn a_very_thin_slab_stays_convex() {
    for (seed, thickness) in [1e-6, 1e-7, 1e-8].into_iter().enumerate() {
        let (hull, _) = grown_slab(seed as u64, thickness);
        hull.validate(true).unwrap_or_else(|e| panic!("thickness {thickness:e}: {e}"));
    }
}

/// A ridge of four facets can leave twin facets (the same vertices) linked to each other
/// across more than one ridge. Here a square's hull gets such a digon of twins on its
/// bottom edge, the second twin's hyperplane a little lower (within its error bound):
/// a surface closed mod 2, as the links pair up the four facets on each end of the
/// edge. A point beyond the first twin but not the second replaces the first by two
/// facets, each across one ridge of the second, and the second twin's slots must each
/// link to the new facet on its own ridge, not both to the first one written.
#[test]
fn twins_linked_twice_are_relinked_ridge_by_ridge() {
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut hull = ConvexHull::<2>::new(&square, HullConfig::default()).unwrap();
    let bottom = hull.facets().find(|f| f.vertices.iter().all(|&v| v <= 1)).unwrap();
    let (normal, offset, vertices) = (*bottom.normal, bottom.offset, *bottom.vertices);
    let low = 1e-3;
    let first = hull.push_facet(vertices, [0; 2], normal, offset, 0.0);
    let second = hull.push_facet(vertices, [0; 2], normal, offset + low, low);
    hull.facets[first].neighbors = [second as Ix; 2];
    hull.facets[second].neighbors = [first as Ix; 2];
    hull.validate(true).unwrap();
    assert_eq!(hull.non_manifold_ridges(), 2);
    let added = hull.add_point_near([0.5, -0.5 * low], Some(first)).unwrap();
    assert_eq!(added, Insertion::Added { new_facets: 2 });
    hull.validate(false).unwrap();
    assert!(hull.facet(second).is_some_and(|f| f.vertices == &vertices));
    let links = hull.facets[second].neighbors;
    assert!(links[0] != links[1] && !links.contains(&(first as Ix)), "{links:?}");
}

/// Solves the 7×7 system `a·x = b` by Gaussian elimination with partial pivoting;
/// `None` when a pivot is below 10⁻¹² of the largest entry.
fn solve7(mut a: [[f64; 7]; 7], mut b: [f64; 7]) -> Option<[f64; 7]> {
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for c in 0..7 {
        let p = (c..7).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..7 {
            let f = a[r][c] / a[c][c];
            for k in c..7 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 7];
    for c in (0..7).rev() {
        x[c] = (b[c] - (c + 1..7).map(|k| a[c][k] * x[k]).sum::<f64>()) / a[c][c];
    }
    Some(x)
}

/// How many facet simplices the ray `p + s·d` (s > 0) crosses, with every point first
/// mapped by `map` (an affine map keeps crossings); `None` when a crossing is too near
/// a simplex's boundary or the ray's start to count with certainty.
fn crossings(hull: &ConvexHull<6>, map: &dyn Fn(&[f64; 6]) -> [f64; 6], p: &[f64; 6], d: &[f64; 6]) -> Option<usize> {
    const NEAR: f64 = 1e-9;
    let points = hull.points();
    let mut count = 0;
    for f in hull.facets() {
        // Σ λᵢ vᵢ − s·d = p and Σ λᵢ = 1.
        let v: Vec<[f64; 6]> = f.vertices.iter().map(|&i| map(&points[i as usize])).collect();
        let mut a = [[0.0; 7]; 7];
        let mut b = [0.0; 7];
        for k in 0..6 {
            for (i, vi) in v.iter().enumerate() {
                a[k][i] = vi[k];
            }
            a[k][6] = -d[k];
            b[k] = p[k];
        }
        a[6][..6].fill(1.0);
        b[6] = 1.0;
        // Singular: a ray parallel to the facet's hyperplane (which random rays are not)
        // or a flat simplex; either way the count is not certain.
        let x = solve7(a, b)?;
        let (lambda, s) = (&x[..6], x[6]);
        let least = lambda.iter().copied().fold(f64::INFINITY, f64::min);
        if least.abs() < NEAR || s.abs() < NEAR {
            return None;
        }
        if least > 0.0 && s > 0.0 {
            count += 1;
        }
    }
    Some(count)
}

/// The lower-bound certificate (`offset_slack`) rests on the facet simplices forming a
/// surface closed mod 2 that encloses the interior point, and with it the origin, an odd
/// number of times. `validate` checks the closure (the links pair up the facets on each
/// ridge); this counts the enclosure itself, as ray crossings, on slabs thin enough to
/// have ridges in four facets, and on a round hull. Crossings are counted with the slab
/// stretched back to round (an affine map keeps them), where the count is well posed.
#[test]
fn the_interior_point_and_the_origin_are_enclosed_an_odd_number_of_times() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut non_manifold = 0;
    let mut counted = 0;
    for (seed, thickness) in [(11, 1e-8), (0, 1e-8), (13, 1e-8), (0, 1e-9), (4, 1.0)] {
        let (hull, _) = grown_slab(seed, thickness);
        non_manifold += hull.non_manifold_ridges();
        let map =
            move |x: &[f64; 6]| -> [f64; 6] { std::array::from_fn(|k| if k == 5 { x[k] / thickness } else { x[k] }) };
        // The count's control: a point outside every input point's reach is enclosed an
        // even number of times.
        let mut starts = vec![
            ("the interior point", map(&hull.interior), 1),
            ("a point outside", [3.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0),
        ];
        if hull.nearest_facet().offset > hull.offset_slack() {
            starts.push(("the origin", [0.0; 6], 1));
        }
        for (what, p, parity) in starts {
            let mut rays = 0;
            for _ in 0..40 {
                let d: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                let Some(n) = crossings(&hull, &map, &p, &d) else { continue };
                assert!(n % 2 == parity, "seed {seed}, thickness {thickness:e}: a ray from {what} crosses {n} facets");
                rays += 1;
            }
            assert!(rays >= 20, "seed {seed}, thickness {thickness:e}: only {rays} rays from {what} were counted");
            counted += rays;
        }
    }
    assert!(non_manifold > 0, "no ridge lies in four facets, so the test shows little");
    println!("{counted} rays counted, {non_manifold} ridges in four or more facets");
}
