//! Tests of the quality measures against independent references: a dense full
//! DGWS_Q2 hull from below and dense direction sampling of the exact support from above.

use super::*;
use grasp::{Contact, Witness};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const RADIUS: f64 = 0.05;

fn reference() -> TorqueReference {
    TorqueReference::new([0.0; 3], RADIUS).unwrap()
}

fn mu(x: f64) -> Friction {
    Friction::new(x).unwrap()
}

fn unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    loop {
        let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 0.1 && n <= 1.0 {
            return v.map(|x| x / n);
        }
    }
}

/// `k` contacts uniform on a sphere of radius 5 cm with outward normals.
fn sphere_grasp(rng: &mut ChaCha8Rng, k: usize) -> Grasp {
    Grasp::new(
        (0..k)
            .map(|_| {
                let d = unit(rng);
                Contact::new(d.map(|x| x * RADIUS), d).unwrap()
            })
            .collect(),
    )
    .unwrap()
}

fn exact(grasp: &Grasp, friction: Friction, r: TorqueReference) -> QualityReport {
    SphereEvaluator::new(friction, r, Method::Exact).unwrap().try_quality(grasp).unwrap()
}

fn value(method: Method, grasp: &Grasp, friction: Friction) -> f64 {
    let q = SphereEvaluator::new(friction, reference(), method).unwrap().try_quality(grasp).unwrap().quality;
    match q {
        Quality::ForceClosure(b) => b.lower,
        _ => 0.0,
    }
}

/// An upper bound on the exact Q from above: the smallest exact support value over
/// many random unit directions, each then polished by a random local search.
fn sampled_upper(gws: &GraspWrenchSpace, rng: &mut ChaCha8Rng, samples: usize) -> f64 {
    let h = |u: &Wrench| gws.support(&u.normalize()).0;
    let mut best: Vec<(f64, Wrench)> = (0..samples)
        .map(|_| {
            let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0));
            (h(&u), u)
        })
        .collect();
    best.sort_by(|a, b| a.0.total_cmp(&b.0));
    best.truncate(24);
    let mut overall = f64::INFINITY;
    for (mut v, mut u) in best {
        let mut step = 0.3;
        while step > 1e-7 {
            let mut improved = false;
            for _ in 0..150 {
                let cand = (u.normalize() + Wrench::from_fn(|_, _| rng.random_range(-step..step))).normalize();
                let hv = h(&cand);
                if hv < v {
                    v = hv;
                    u = cand;
                    improved = true;
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        overall = overall.min(v);
    }
    overall
}

/// Certified bounds `b` of `gws`'s Q against the two independent references: a dense
/// full DGWS_Q2 hull with `edges` unit-norm edges (inside the exact GWS) from below, and
/// `samples` sampled and polished exact supports from above; and the gap converged.
fn bracket(
    gws: &GraspWrenchSpace,
    b: Bounds,
    edges: usize,
    samples: usize,
    rng: &mut ChaCha8Rng,
) -> Result<(), TestCaseError> {
    let points = minkowski_points(gws, edges, EdgeConvention::UnitNorm).unwrap();
    let below = full_hull_quality(&points, &QualityConfig::default()).unwrap().quality.bounds().lower;
    prop_assert!(below <= b.upper * (1.0 + 1e-9), "dense Q2 {} above upper {}", below, b.upper);
    let above = sampled_upper(gws, rng, samples);
    prop_assert!(b.lower <= above * (1.0 + 1e-9), "lower {} above sampled {}", b.lower, above);
    // How tight the sampling is depends on the grasp; `tetrahedral_grasp_has_a_symmetric_value`
    // checks it where it is reliable.
    prop_assert!(b.upper - b.lower <= 1e-3 * b.upper + 1e-9);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, rng_seed: proptest::test_runner::RngSeed::Fixed(16), ..ProptestConfig::default() })]

    /// lower ≤ Q ≤ upper against two independent references: a dense full DGWS_Q2 hull
    /// from below and dense direction sampling of the exact support from above.
    #[test]
    fn bounds_bracket_independent_references(seed in any::<u64>(), mu_v in 0.2f64..1.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, 3);
        let f = mu(mu_v);
        let report = exact(&grasp, f, reference());
        // Only force-closure grasps have a value to bracket; others are rejected and redrawn.
        prop_assume!(report.quality.is_force_closure());
        let Quality::ForceClosure(b) = report.quality else { unreachable!() };
        let gws = GraspWrenchSpace::new(&grasp, f, &reference());
        bracket(&gws, b, 16, 20000, &mut rng)?;
    }
}

#[test]
fn linf_incremental_equals_full_minkowski_hull() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut checked = 0;
    for _ in 0..30 {
        let k = 3 + checked % 2;
        let grasp = sphere_grasp(&mut rng, k);
        for conv in [EdgeConvention::UnitNorm, EdgeConvention::UnitNormal] {
            let m = 6;
            let incremental = value(Method::Linf { edges: m, convention: conv }, &grasp, mu(0.5));
            let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
            let full = full_hull_quality(&minkowski_points(&gws, m, conv).unwrap(), &QualityConfig::default()).unwrap();
            let full = match full.quality {
                Quality::ForceClosure(b) => b.lower,
                _ => 0.0,
            };
            assert!((incremental - full).abs() <= 1e-9 * full.max(1e-3), "k {k} {conv:?}: {incremental} vs {full}");
            if full > 0.0 {
                checked += 1;
            }
        }
    }
    assert!(checked >= 10);
}

#[test]
fn q1_uses_the_union_hull() {
    // Q1 must equal the full hull of the union of edge wrenches, computed here directly
    // on the convention's own edges (the measure computes unit-normal ones at unit norm).
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..20 {
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.4), &reference());
        for convention in [EdgeConvention::UnitNorm, EdgeConvention::UnitNormal] {
            let points: Vec<[f64; 6]> =
                union_points(&gws, 8, convention).unwrap().iter().map(|w| std::array::from_fn(|i| w[i])).collect();
            let h = hull::ConvexHull::<6>::new(&points, hull::HullConfig::default()).unwrap();
            let eps = h.facets().map(|f| f.offset).fold(f64::INFINITY, f64::min);
            let q1 = value(Method::L1 { edges: 8, convention }, &grasp, mu(0.4));
            assert!(
                (q1 - eps.max(0.0)).abs() < 1e-12 || (eps <= 0.0 && q1 == 0.0),
                "{convention:?}: {q1} against {eps}"
            );
        }
    }
}

#[test]
fn a_polytope_of_any_finite_size_is_measured() {
    // The cross-polytope `conv{±s e_k}` has ε = s/√6 (closed form), at every scale a
    // caller may give: squares of coordinates above 10¹⁵⁴ overflow, and the hull of
    // points at 10¹⁶⁰ was refused as thin, or at 10³⁰⁸ indexed an empty list. Moved off
    // the origin by 2s along x, it is not force closure, with −x as the witness.
    for e in [-300, -200, -150, -20, 0, 20, 150, 200, 300, 308] {
        let s = 10f64.powi(e).min(f64::MAX / 4.0);
        let cross: Vec<Wrench> = (0..12)
            .map(|i| {
                let mut w = Wrench::zeros();
                w[i / 2] = if i % 2 == 0 { s } else { -s };
                w
            })
            .collect();
        let config = QualityConfig { zero_support: 1e-12 * s, abs_tol: 1e-9 * s, ..QualityConfig::default() };
        let q = full_hull_quality(&cross, &config).unwrap().quality;
        let Quality::ForceClosure(b) = q else { panic!("s {s:e}: {q:?}") };
        let exact = s / 6f64.sqrt();
        assert!(b.lower <= exact && exact <= b.upper && b.upper - b.lower <= 1e-9 * exact, "s {s:e}: {b:?}, {exact:e}");
        let off: Vec<Wrench> = cross.iter().map(|w| w + Wrench::new(2.0 * s, 0.0, 0.0, 0.0, 0.0, 0.0)).collect();
        match full_hull_quality(&off, &config).unwrap().quality {
            Quality::NotForceClosure(w) => {
                let h = off.iter().map(|p| w.direction.dot(p)).fold(f64::NEG_INFINITY, f64::max);
                assert!(
                    h <= w.support && w.support < 0.0 && (w.direction.norm() - 1.0).abs() < 1e-12,
                    "s {s:e}: {w:?}"
                );
            }
            q => panic!("s {s:e}: {q:?}"),
        }
    }
}

#[test]
fn any_friction_coefficient_gets_the_limit_of_its_neighbours() {
    // μ up to the largest f64: the cones approach half-spaces (cut by the unit ball),
    // and each measure's value approaches its value at μ = 10⁸, where `1 + μ²` is still
    // finite; the unit-normal edges, √(1 + μ²) ≈ μ long, scale their measures by it.
    // `1 + μ²` overflowed above about 1.3·10¹⁵⁴, the support along the cone's boundary
    // became 0, and the exact measure "proved" these grasps not force closure.
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let mut checked = 0;
    while checked < 6 {
        let grasp = sphere_grasp(&mut rng, 3 + checked % 3);
        let at = |method: Method, x: f64| {
            SphereEvaluator::new(mu(x), reference(), method).unwrap().try_quality(&grasp).unwrap().quality
        };
        let Quality::ForceClosure(base) = at(Method::Exact, 1e8) else { continue };
        for x in [1e100, 1e160, 1e300, f64::MAX] {
            let Quality::ForceClosure(b) = at(Method::Exact, x) else { panic!("μ {x:e}: {:?}", at(Method::Exact, x)) };
            assert!(
                b.lower <= base.upper * (1.0 + 1e-6) && base.lower <= b.upper * (1.0 + 1e-6),
                "μ {x:e}: {b:?} {base:?}"
            );
            for (l, n) in [
                (
                    Method::L1 { edges: 8, convention: EdgeConvention::UnitNorm },
                    Method::L1 { edges: 8, convention: EdgeConvention::UnitNormal },
                ),
                (
                    Method::Linf { edges: 6, convention: EdgeConvention::UnitNorm },
                    Method::Linf { edges: 6, convention: EdgeConvention::UnitNormal },
                ),
            ] {
                let (Quality::ForceClosure(lb), Quality::ForceClosure(nb), Quality::ForceClosure(base)) =
                    (at(l, x), at(n, x), at(l, 1e8))
                else {
                    panic!("μ {x:e}, {l:?}: {:?} {:?} {:?}", at(l, x), at(n, x), at(l, 1e8));
                };
                assert!((lb.lower - base.lower).abs() <= 1e-6 * base.lower, "μ {x:e}, {l:?}: {lb:?} {base:?}");
                let s = x.hypot(1.0);
                assert!(nb.lower <= lb.upper * s && nb.upper >= lb.lower * s, "μ {x:e}, {n:?}: {nb:?} {lb:?}");
                // Above 10³⁰⁰ the unit-normal value in N can exceed the largest f64: its
                // upper bound is then ∞, which still holds.
                assert!(nb.lower.is_finite() && (x > 1e300 || nb.upper.is_finite()), "μ {x:e}, {n:?}: {nb:?}");
            }
        }
        checked += 1;
    }
}

/// One degenerate grasp: the verdict must be NotForceClosure with a witness that holds
/// for the method's own wrench space.
fn check_not_fc(name: &str, grasp: Grasp) {
    let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
    let conv = EdgeConvention::UnitNorm;
    let l1 = UnionGws::new(&gws, 8, conv).unwrap();
    let linf = LinearizedGws::new(&gws, 8, conv).unwrap();
    let sets: [(Method, &dyn Support); 3] = [
        (Method::Exact, &gws),
        (Method::L1 { edges: 8, convention: conv }, &l1),
        (Method::Linf { edges: 8, convention: conv }, &linf),
    ];
    for (method, set) in sets {
        let q = SphereEvaluator::new(mu(0.5), reference(), method).unwrap().try_quality(&grasp).unwrap().quality;
        let Quality::NotForceClosure(Witness { direction, support }) = q else { panic!("{name} {method:?}: {q:?}") };
        assert!((direction.norm() - 1.0).abs() < 1e-9, "{name}");
        let (h, _) = set.support(&direction);
        assert!(h <= 1e-9, "{name} {method:?}: support {h} along the witness");
        assert!(support <= 1e-9);
    }
}

fn c(p: [f64; 3], n: [f64; 3]) -> Contact {
    Contact::new(p, n).unwrap()
}

#[test]
fn degenerate_grasps_are_not_force_closure() {
    let r = RADIUS;
    check_not_fc("one contact", Grasp::new(vec![c([0.0, 0.0, r], [0.0, 0.0, 1.0])]).unwrap());
    check_not_fc(
        "two antipodal contacts",
        Grasp::new(vec![c([0.0, 0.0, r], [0.0, 0.0, 1.0]), c([0.0, 0.0, -r], [0.0, 0.0, -1.0])]).unwrap(),
    );
    check_not_fc(
        "two skew contacts",
        Grasp::new(vec![c([r, 0.0, 0.0], [1.0, 0.0, 0.0]), c([0.0, r, 0.0], [0.0, 1.0, 0.0])]).unwrap(),
    );
    check_not_fc(
        "parallel normals",
        Grasp::new(vec![
            c([0.0, 0.0, r], [0.0, 0.0, 1.0]),
            c([0.01, 0.0, r], [0.0, 0.0, 1.0]),
            c([0.0, 0.01, r], [0.0, 0.0, 1.0]),
            c([-0.01, -0.01, r], [0.0, 0.0, 1.0]),
        ])
        .unwrap(),
    );
    check_not_fc("coincident points", Grasp::new(vec![c([0.0, 0.0, r], [0.0, 0.0, 1.0]); 4]).unwrap());
    check_not_fc(
        "coincident points, different normals",
        Grasp::new(vec![
            c([0.0, 0.0, r], [0.0, 0.0, 1.0]),
            c([0.0, 0.0, r], [0.0, 1.0, 1.0]),
            c([0.0, 0.0, r], [1.0, 0.0, 1.0]),
        ])
        .unwrap(),
    );
    check_not_fc(
        "one hemisphere",
        Grasp::new(vec![
            c([0.0, 0.0, r], [0.0, 0.0, 1.0]),
            c([r, 0.0, 0.0], [1.0, 0.0, 0.0]),
            c([0.0, r, 0.0], [0.0, 1.0, 0.0]),
            c([0.03, 0.03, 0.0244], [0.6, 0.6, 0.4879]),
        ])
        .unwrap(),
    );
}

/// Contacts on a line but for the middle one, `delta` off it: the span is deficient to
/// the rank tolerance for small `delta` without being flat. Whatever the verdict, its
/// evidence must hold for the set itself: a NotForceClosure witness has support at most
/// `zero_support` along its direction (recomputed here), and a ForceClosure lower bound
/// is positive and below the support in sampled directions.
#[test]
fn a_nearly_flat_span_gets_a_verdict_its_evidence_supports() {
    let r = RADIUS;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for delta in [0.0, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6] {
        let grasp = Grasp::new(vec![
            c([-r, 0.0, 0.0], [0.0, 0.3, 1.0]),
            c([0.0, delta, 0.0], [0.0, 1.0, -0.2]),
            c([r, 0.0, 0.0], [0.0, -0.6, -1.0]),
            c([0.5 * r, 0.0, 0.0], [0.0, -1.0, 0.1]),
        ])
        .unwrap();
        let gws = GraspWrenchSpace::new(&grasp, mu(0.8), &reference());
        let config = QualityConfig::default();
        for goal in [Goal::Value, Goal::ForceClosure] {
            let eval = SphereEvaluator::new(mu(0.8), reference(), Method::Exact)
                .unwrap()
                .with_config(QualityConfig { goal, ..config });
            match eval.try_quality(&grasp).map(|r| r.quality) {
                Ok(Quality::NotForceClosure(Witness { direction, support })) => {
                    let (h, _) = gws.support(&direction);
                    assert!(
                        support <= config.zero_support && h <= config.zero_support,
                        "δ = {delta}, {goal:?}: witness support {support}, recomputed {h}"
                    );
                }
                Ok(Quality::ForceClosure(b)) => {
                    assert!(b.lower > 0.0, "δ = {delta}");
                    let sampled = sampled_upper(&gws, &mut rng, 2000);
                    assert!(b.lower <= sampled * (1.0 + 1e-9), "δ = {delta}: {b:?} above {sampled}");
                }
                Ok(Quality::Undecided(_)) | Err(Error::Thin { .. }) => {}
                other => panic!("δ = {delta}, {goal:?}: {other:?}"),
            }
        }
    }
}

/// A polytope's support, for sets no grasp makes.
struct Points(Vec<Wrench>);

impl Support for Points {
    fn support(&self, u: &Wrench) -> (f64, Wrench) {
        let w = self.0.iter().max_by(|a, b| u.dot(a).total_cmp(&u.dot(b))).unwrap();
        (u.dot(w), *w)
    }
}

/// The baselines' full hull on sets with nothing to measure: no points, the origin
/// alone or many times, and one point. The empty set is a typed error (its support, −∞,
/// would be a witness no caller can print as JSON); each of the others is a verdict
/// with a witness whose support is zero. None may loop (a scale test that took a
/// largest coordinate of 0 as far from unit size would rescale a set of zeros by 2⁻¹⁰²²
/// without end).
#[test]
fn a_full_hull_of_nothing_is_a_verdict_or_a_typed_error() {
    let config = QualityConfig::default();
    let sets: [(&str, Vec<Wrench>); 4] = [
        ("no points", vec![]),
        ("the origin", vec![Wrench::zeros()]),
        ("the origin 20 times", vec![Wrench::zeros(); 20]),
        ("one point", vec![Wrench::new(1.0, 0.0, 0.0, 0.0, 0.5, 0.0)]),
    ];
    for (what, points) in sets {
        let outcome = full_hull_quality(&points, &config);
        // Only the empty set is refused; the others are sets a grasp can give.
        assert_eq!(what == "no points", outcome.is_err(), "{what}: {outcome:?}");
        match outcome {
            Ok(r) => {
                let Quality::NotForceClosure(w) = r.quality else { panic!("{what}: {r:?}") };
                let support = points.iter().map(|p| w.direction.dot(p)).fold(f64::NEG_INFINITY, f64::max);
                assert!(support <= w.support && w.support <= config.zero_support, "{what}: {w:?}");
            }
            Err(e) => assert_eq!(e, Error::NoPoints, "{what}"),
        }
    }
}

/// A cross-polytope squashed along one axis: flat to zero support there is not force
/// closure (the rank test's witness); thinner than the hull's tolerance but reaching
/// out both ways is `Error::Thin`; thick enough, a value.
#[test]
fn a_set_thinner_than_the_hull_is_a_typed_error() {
    let set = |t: f64| {
        let mut p: Vec<Wrench> = (0..5).flat_map(|i| [Wrench::ith(i, 1.0), Wrench::ith(i, -1.0)]).collect();
        p.extend([Wrench::ith(5, t), Wrench::ith(5, -t)]);
        Points(p)
    };
    let run = |t: f64| {
        let s = set(t);
        sphere_quality(&s, s.0.clone(), &QualityConfig::default())
    };
    let q = run(1e-13).unwrap().quality;
    let Quality::NotForceClosure(w) = q else { panic!("{q:?}") };
    assert!(w.support <= 1e-12 && w.direction[5].abs() > 0.99, "{w:?}");
    let e = run(1e-11).unwrap_err();
    assert!(matches!(e, Error::Thin { missing: 1, .. }), "{e:?}");
    assert!(e.to_string().contains("thinner than the hull's tolerance"), "{e}");
    let q = run(1e-6).unwrap().quality;
    let b = q.bounds();
    assert!(q.is_force_closure() && (b.lower - 1e-6).abs() < 1e-9 && b.upper >= b.lower, "{q:?}");
    // The full-hull baseline decides the same sets the same way.
    let full = |t: f64| full_hull_quality(&set(t).0, &QualityConfig::default());
    assert!(matches!(full(1e-13).unwrap().quality, Quality::NotForceClosure(w) if w.support <= 1e-12));
    assert!(matches!(full(1e-11), Err(Error::Thin { missing: 1, .. })), "{:?}", full(1e-11));
    let b = full(1e-6).unwrap().quality.bounds();
    assert!((b.lower - 1e-6).abs() < 1e-9, "{b:?}");
    // Flat in an affine hyperplane that misses the origin, on either side of it: not
    // force closure, with the points' support along the witness (pointing away from the
    // hyperplane) below zero.
    for side in [-0.5, 0.5] {
        let off: Vec<Wrench> = (0..5)
            .flat_map(|i| [Wrench::ith(i, 1.0), Wrench::ith(i, -1.0)])
            .map(|w| w + Wrench::ith(5, side))
            .collect();
        let q = full_hull_quality(&off, &QualityConfig::default()).unwrap().quality;
        let Quality::NotForceClosure(w) = q else { panic!("side {side}: {q:?}") };
        let reach = off.iter().map(|p| w.direction.dot(p)).fold(f64::NEG_INFINITY, f64::max);
        assert!((w.support + 0.5).abs() < 1e-12 && reach <= w.support + 1e-12, "side {side}: {w:?}");
    }
    // Thin in two directions: the error names both.
    let mut two: Vec<Wrench> = (0..4).flat_map(|i| [Wrench::ith(i, 1.0), Wrench::ith(i, -1.0)]).collect();
    two.extend([4, 5].into_iter().flat_map(|i| [Wrench::ith(i, 1e-11), Wrench::ith(i, -1e-11)]));
    let e = full_hull_quality(&two, &QualityConfig::default()).unwrap_err();
    assert!(matches!(e, Error::Thin { missing: 2, .. }), "{e:?}");
}

/// The torque length must be commensurate with the lever arms: a typed error names the
/// contact and the ratio outside [1e-6, 1e6]; at the ends of the range, and for contacts
/// all at the reference point, there is a verdict.
#[test]
fn a_torque_length_far_from_the_grasp_is_a_typed_error() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let grasp = sphere_grasp(&mut rng, 4);
    let at = |lambda: f64| {
        let r = TorqueReference::new([0.0; 3], lambda).unwrap();
        SphereEvaluator::new(mu(0.5), r, Method::Exact).unwrap().try_quality(&grasp)
    };
    for lambda in [RADIUS * 1e7, RADIUS * 1e-7, 1e300] {
        let e = at(lambda).unwrap_err();
        let Error::LeverRatio { ratio, .. } = e else { panic!("λ = {lambda}: {e:?}") };
        assert!((ratio - RADIUS / lambda).abs() <= 1e-9 * ratio, "λ = {lambda}: {ratio}");
        assert!(e.to_string().contains("choose λ near the grasp's size"));
    }
    for lambda in [RADIUS * 0.99e6, RADIUS * 1.01e-6] {
        assert!(at(lambda).is_ok(), "λ = {lambda}");
    }
    // A contact at 1e300 m overflows nothing: the ratio is named.
    let far = Grasp::new(vec![c([1e300, 0.0, 0.0], [1.0, 0.0, 0.0]), c([0.0, 0.0, RADIUS], [0.0, 0.0, 1.0])]).unwrap();
    let e = SphereEvaluator::new(mu(0.5), reference(), Method::Exact).unwrap().try_quality(&far).unwrap_err();
    assert!(matches!(e, Error::LeverRatio { contact: 0, .. }), "{e:?}");
    // A lever that overflows to infinity is named as infinite, not passed over; of two
    // contacts equally far out, the first is named.
    let evaluator = |at: [f64; 3]| SphereEvaluator::new(mu(0.5), TorqueReference::new(at, 1.0).unwrap(), Method::Exact);
    let overflow =
        Grasp::new(vec![c([1.5e308, 0.0, 0.0], [1.0, 0.0, 0.0]), c([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])]).unwrap();
    let e = evaluator([-1.5e308, 0.0, 0.0]).unwrap().try_quality(&overflow).unwrap_err();
    assert!(matches!(e, Error::LeverRatio { contact: 0, ratio } if ratio == f64::INFINITY), "{e:?}");
    let pair =
        Grasp::new(vec![c([1e300, 0.0, 0.0], [1.0, 0.0, 0.0]), c([-1e300, 0.0, 0.0], [-1.0, 0.0, 0.0])]).unwrap();
    let e = evaluator([0.0; 3]).unwrap().try_quality(&pair).unwrap_err();
    assert!(matches!(e, Error::LeverRatio { contact: 0, .. }), "{e:?}");
    // Every contact at the reference point: torques are exactly zero, not badly scaled.
    let at_r = Grasp::new(vec![c([0.0; 3], [0.0, 0.0, 1.0]), c([0.0; 3], [0.0, 0.0, -1.0])]).unwrap();
    let q = SphereEvaluator::new(mu(0.5), reference(), Method::Exact).unwrap().try_quality(&at_r).unwrap();
    assert!(matches!(q.quality, Quality::NotForceClosure(_)), "{q:?}");
}

#[test]
fn bad_values_are_typed_errors() {
    assert!(matches!(Contact::new([f64::NAN, 0.0, 0.0], [0.0, 0.0, 1.0]), Err(grasp::Error::NonFinite { .. })));
    assert!(matches!(Contact::new([0.0; 3], [0.0; 3]), Err(grasp::Error::ZeroNormal { .. })));
    assert!(matches!(Friction::new(-0.1), Err(grasp::Error::Friction { .. })));
    assert_eq!(
        SphereEvaluator::new(mu(0.5), reference(), Method::L1 { edges: 2, convention: EdgeConvention::UnitNorm })
            .unwrap_err(),
        Error::EdgeCount { edges: 2 }
    );
    // Too many edges is refused at once too, naming the count (100,000 edges per cone
    // took 40 s and a gigabyte to outgrow the hull's facet budget).
    for method in [
        Method::L1 { edges: MAX_EDGES + 1, convention: EdgeConvention::UnitNorm },
        Method::Linf { edges: 100_000, convention: EdgeConvention::UnitNormal },
    ] {
        let e = SphereEvaluator::new(mu(0.5), reference(), method).unwrap_err();
        assert!(matches!(e, Error::EdgeCount { .. }) && e.to_string().contains("got "), "{e}");
    }
    // A full hull past its facet budget is a typed error, not the machine's memory: the
    // DGWS_Q1 hull of 4 contacts × 64 edges has about 2·10⁵ facets.
    let grasp4 = sphere_grasp(&mut ChaCha8Rng::seed_from_u64(3), 4);
    let budget =
        QualityConfig { hull: hull::HullConfig { max_facets: 20_000, ..Default::default() }, ..Default::default() };
    let eval =
        SphereEvaluator::new(mu(0.5), reference(), Method::L1 { edges: 64, convention: EdgeConvention::UnitNorm })
            .unwrap()
            .with_config(budget);
    assert_eq!(eval.try_quality(&grasp4).unwrap_err(), Error::Hull(hull::HullError::TooManyFacets { limit: 20_000 }));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let grasp = sphere_grasp(&mut rng, 4);
    let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
    let initial = gws.edge_wrenches(4, EdgeConvention::UnitNorm);
    let cfg = QualityConfig::default();
    assert_eq!(task_quality(&gws, initial.clone(), &[], &cfg).unwrap_err(), Error::EmptyTask);
    assert_eq!(
        task_quality(&gws, initial.clone(), &[Wrench::zeros()], &cfg).unwrap_err(),
        Error::ZeroTask { index: 0 }
    );
    let nan = Wrench::new(1.0, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        task_quality(&gws, initial, &[Wrench::x(), nan], &cfg),
        Err(Error::NonFiniteTask { index: 1, .. })
    ));
    let too_many = minkowski_points(
        &GraspWrenchSpace::new(&sphere_grasp(&mut rng, 8), mu(0.5), &reference()),
        16,
        EdgeConvention::UnitNorm,
    );
    assert!(matches!(too_many, Err(Error::TooManyPoints { .. })));
}

#[test]
fn tetrahedral_grasp_has_a_symmetric_value() {
    // Four contacts at the vertices of a regular tetrahedron, μ = 0.5: the value is
    // known only numerically, so check it against the dense references.
    let s = RADIUS / 3f64.sqrt();
    let dirs = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
    let grasp = Grasp::new(dirs.iter().map(|d| c(d.map(|x| x * s), *d)).collect()).unwrap();
    let report = exact(&grasp, mu(0.5), reference());
    let b = report.quality.bounds();
    assert!(report.quality.is_force_closure());
    let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let above = sampled_upper(&gws, &mut rng, 3000);
    assert!(b.lower <= above && above <= b.upper * 1.01, "{b:?} {above}");
}

#[test]
fn task_wrenches_against_references() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut checked = 0;
    for _ in 0..8 {
        let grasp = sphere_grasp(&mut rng, 4);
        let f = mu(0.5);
        let gws = GraspWrenchSpace::new(&grasp, f, &reference());
        let tasks: Vec<Wrench> = (0..5).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &tasks, &QualityConfig::default())
            .unwrap();
        let b = tq.bounds;
        assert!(b.upper - b.lower <= 1e-3 * b.upper + 1e-9, "{b:?}");
        // From above: for any u with u·t > 0, s ≤ h(u) / u·t.
        let t = tasks[tq.worst];
        let mut above = f64::INFINITY;
        for _ in 0..20000 {
            let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let ut = u.dot(&t);
            if ut > 0.0 {
                above = above.min(gws.support(&u).0 / ut);
            }
        }
        assert!(b.lower <= above * (1.0 + 1e-9), "{b:?} above {above}");
        // From below: ray shooting against a dense full DGWS_Q2 hull.
        let points: Vec<[f64; 6]> = minkowski_points(&gws, 8, EdgeConvention::UnitNorm)
            .unwrap()
            .iter()
            .map(|w| std::array::from_fn(|i| w[i]))
            .collect();
        let h = hull::ConvexHull::<6>::new(&points, hull::HullConfig::default()).unwrap();
        let below = tasks
            .iter()
            .map(|t| {
                h.facets()
                    .filter_map(|fa| {
                        let nt: f64 = (0..6).map(|k| fa.normal[k] * t[k]).sum();
                        (nt > 0.0).then(|| fa.offset.max(0.0) / nt)
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(below <= b.upper * (1.0 + 1e-9), "{b:?} below {below}");
        if below > 0.0 {
            checked += 1;
        }
    }
    assert!(checked >= 2);
}

/// The task measure counts its refinements and stops at `max_iterations`, and bounds
/// that stop short of the tolerance there are not reported converged (but hold the
/// value the full run converges to).
#[test]
fn the_task_measure_stops_at_its_iteration_cap_unconverged() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut checked = 0;
    while checked < 4 {
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let tasks: Vec<Wrench> = (0..3).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let full = task_quality(&gws, gws.initial_wrenches(), &tasks, &QualityConfig::default()).unwrap();
        if full.resists() != Some(true) {
            continue;
        }
        assert!(full.converged && full.iterations > 3, "{full:?}");
        let capped = QualityConfig { max_iterations: 3, ..QualityConfig::default() };
        let short = task_quality(&gws, gws.initial_wrenches(), &tasks, &capped).unwrap();
        let (b, f) = (short.bounds, full.bounds);
        assert!(short.iterations <= 3 && !short.converged, "{short:?}");
        assert!(b.lower <= f.upper * (1.0 + 1e-9) && f.lower <= b.upper * (1.0 + 1e-9), "{b:?} {f:?}");
        checked += 1;
    }
}

#[test]
fn task_wrenches_of_any_length_meet_the_relative_tolerance() {
    // The scale of `c·t` is that of `t` over `c`, and the stopping rule's absolute part
    // is taken along the task wrench (1e-9 N), so its bounds meet the relative tolerance
    // at every length. With `abs_tol` on the scale itself, a task wrench of 10⁸ N
    // (`s ≈ 10⁻⁸`) stopped with bounds 7 % apart, reported converged.
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut checked = 0;
    while checked < 4 {
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let tasks: Vec<Wrench> = (0..2).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let cfg = QualityConfig::default();
        let unit = task_quality(&gws, gws.initial_wrenches(), &tasks, &cfg).unwrap();
        if unit.resists() != Some(true) {
            continue;
        }
        for e in [-6, 3, 8, 100, 300] {
            let c = 10f64.powi(e);
            let long: Vec<Wrench> = tasks.iter().map(|t| t * c).collect();
            let q = task_quality(&gws, gws.initial_wrenches(), &long, &cfg).unwrap();
            let b = q.bounds;
            assert!(q.converged && b.upper - b.lower <= cfg.rel_tol * b.upper, "×10^{e}: {q:?}");
            // Both intervals hold the true value.
            assert!(b.lower * c <= unit.bounds.upper * (1.0 + 1e-9), "×10^{e}: {b:?} {:?}", unit.bounds);
            assert!(unit.bounds.lower <= b.upper * c * (1.0 + 1e-9), "×10^{e}: {b:?} {:?}", unit.bounds);
        }
        checked += 1;
    }
}

#[test]
fn task_quality_of_all_directions_approaches_the_sphere_value() {
    // The sphere measure is the task measure over every unit wrench; with many unit
    // task wrenches the task value comes down close to it and never below.
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let s = RADIUS / 3f64.sqrt();
    let dirs = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
    let grasp = Grasp::new(dirs.iter().map(|d| c(d.map(|x| x * s), *d)).collect()).unwrap();
    let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
    let sphere = exact(&grasp, mu(0.5), reference()).quality.bounds();
    let tasks: Vec<Wrench> =
        (0..300).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize()).collect();
    let tq =
        task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &tasks, &QualityConfig::default()).unwrap();
    assert!(tq.bounds.upper >= sphere.lower * (1.0 - 1e-9));
    assert!(tq.bounds.lower <= 1.3 * sphere.upper, "{:?} vs {sphere:?}", tq.bounds);
}

fn arb_rotation() -> impl Strategy<Value = nalgebra::Rotation3<f64>> {
    (-3.2f64..3.2, -1.6f64..1.6, -3.2f64..3.2).prop_map(|(a, b, c)| nalgebra::Rotation3::from_euler_angles(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, rng_seed: proptest::test_runner::RngSeed::Fixed(40), ..ProptestConfig::default() })]

    /// Q is invariant under a rigid motion of the grasp with r moved along.
    #[test]
    fn rigid_motion_invariance(seed in any::<u64>(), k in 3usize..6, rot in arb_rotation(), t in prop::array::uniform3(-1.0f64..1.0)) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let shift = nalgebra::Vector3::from(t);
        let r0 = TorqueReference::new([0.01, -0.02, 0.005], RADIUS).unwrap();
        let a = exact(&grasp, mu(0.5), r0).quality;
        let b = exact(&grasp.transformed(&rot, &shift), mu(0.5), r0.transformed(&rot, &shift)).quality;
        prop_assert_eq!(a.is_force_closure(), b.is_force_closure());
        let (ba, bb) = (a.bounds(), b.bounds());
        // Both intervals hold the true value, so they must overlap.
        prop_assert!(ba.lower <= bb.upper * (1.0 + 1e-9) && bb.lower <= ba.upper * (1.0 + 1e-9), "{:?} {:?}", ba, bb);
    }

    /// Q1(m) ≤ Q2(m) ≤ exact Q, with unit-norm edges; for point contacts and (half the
    /// cases) soft fingers, whose linearised cones take each edge with either moment.
    #[test]
    fn q1_le_q2_le_exact(
        seed in any::<u64>(),
        k in 3usize..6,
        m in 3usize..10,
        mu_v in 0.1f64..1.5,
        soft in any::<bool>(),
        gamma in 0.0005f64..0.02,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let f = Friction::soft(mu_v, if soft { gamma } else { 0.0 }).unwrap();
        let conv = EdgeConvention::UnitNorm;
        let q1 = value(Method::L1 { edges: m, convention: conv }, &grasp, f);
        let q2 = value(Method::Linf { edges: m, convention: conv }, &grasp, f);
        let q = exact(&grasp, f, reference()).quality.bounds().upper;
        prop_assert!(q1 <= q2 * (1.0 + 1e-9) + 1e-12, "q1 {} q2 {}", q1, q2);
        prop_assert!(q2 <= q * (1.0 + 1e-9) + 1e-12, "q2 {} exact {}", q2, q);
    }

    /// An extra contact never lowers the exact Q.
    #[test]
    fn extra_contact_never_lowers(seed in any::<u64>(), k in 2usize..5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let more = grasp.with_contact(sphere_grasp(&mut rng, 1).contacts()[0]);
        let a = exact(&grasp, mu(0.5), reference()).quality.bounds();
        let b = exact(&more, mu(0.5), reference()).quality.bounds();
        prop_assert!(a.lower <= b.upper * (1.0 + 1e-9) + 1e-12, "{:?} -> {:?}", a, b);
    }

    /// More friction never lowers the exact Q: the cones, and so the GWS, are nested.
    /// μ runs over the whole finite range, `10⁻²` to `10³⁰⁸`.
    #[test]
    fn more_friction_never_lowers(seed in any::<u64>(), k in 2usize..6, e1 in -2.0f64..308.0, de in 0.0f64..20.0) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let (low, high) = (10f64.powf(e1), 10f64.powf((e1 + de).min(308.0)));
        let a = exact(&grasp, mu(low), reference()).quality;
        let b = exact(&grasp, mu(high.max(low)), reference()).quality;
        prop_assert!(a.bounds().lower <= b.bounds().upper * (1.0 + 1e-9) + 1e-12, "μ {:e} {:?} -> μ {:e} {:?}", low, a, high, b);
        prop_assert!(!(a.is_force_closure() && matches!(b, Quality::NotForceClosure(_))), "{:?} -> {:?}", a, b);
    }

    /// The exact support point is a GWS point: each contact force lies in its cone with
    /// norm at most 1, a soft finger's moment (half the cases) within γ/λ times its
    /// normal force (none for a point contact), and the value is the point's projection.
    #[test]
    fn support_point_is_in_the_gws(
        seed in any::<u64>(),
        k in 1usize..6,
        mu_v in 0.05f64..3.0,
        soft in any::<bool>(),
        gamma in 0.0005f64..0.02,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let gamma = if soft { gamma } else { 0.0 };
        let gws = GraspWrenchSpace::new(&grasp, Friction::soft(mu_v, gamma).unwrap(), &reference());
        let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let (h, w) = gws.support(&u);
        prop_assert!((u.dot(&w) - h).abs() < 1e-12);
        let mut sum = Wrench::zeros();
        for cone in gws.cones() {
            let s = cone.support(&u);
            prop_assert!(cone.contains_force(&s.force, 1e-12));
            prop_assert!(s.force.norm() <= 1.0 + 1e-12);
            prop_assert!(s.torsion.abs() <= gamma / RADIUS * s.force.dot(&cone.axis()) + 1e-15);
            sum += cone.support_wrench(&s);
        }
        prop_assert!((sum - w).norm() < 1e-12);
    }
}

#[test]
fn goals_settle_early_with_valid_bounds() {
    // Force-closure-only, threshold and histogram goals stop early, agree with the full
    // value on the verdict, and keep bounds that bracket the converged value.
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let full = SphereEvaluator::new(mu(0.5), reference(), Method::Exact).unwrap();
    for _ in 0..30 {
        let grasp = sphere_grasp(&mut rng, 4);
        let v = full.try_quality(&grasp).unwrap();
        let q = v.quality.bounds();
        for goal in [
            Goal::ForceClosure,
            Goal::Threshold(0.05),
            Goal::Threshold(0.2),
            Goal::Histogram { bin_width: 0.02, threshold: 0.1 },
            Goal::Histogram { bin_width: f64::NAN, threshold: 0.1 },
        ] {
            let e = full.with_config(QualityConfig { goal, ..QualityConfig::default() }).try_quality(&grasp).unwrap();
            assert_eq!(e.quality.is_force_closure(), v.quality.is_force_closure(), "{goal:?}");
            // (A force-closure decision counts support queries without a hull instead.)
            if goal != Goal::ForceClosure {
                assert!(e.iterations <= v.iterations);
            }
            let b = e.quality.bounds();
            assert!(b.lower <= q.upper * (1.0 + 1e-9) && q.lower <= b.upper * (1.0 + 1e-9), "{goal:?}: {b:?} vs {q:?}");
            if let (Goal::Threshold(t), Quality::ForceClosure(_)) = (goal, e.quality) {
                // The threshold question is answered.
                assert!(b.lower > t || b.upper <= t || b.gap() <= 1e-3 * b.upper + 1e-9, "{goal:?}: {b:?}");
            }
            if let (Goal::Histogram { bin_width: w, threshold: t }, Quality::ForceClosure(_)) = (goal, e.quality) {
                // One bin and one side of the threshold, unless converged anyway.
                let settled = (b.lower / w).floor() == (b.upper / w).floor() && (b.lower > t || b.upper <= t);
                assert!(settled || b.gap() <= 1e-3 * b.upper + 1e-9, "{goal:?}: {b:?}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, rng_seed: proptest::test_runner::RngSeed::Fixed(16), ..ProptestConfig::default() })]

    /// The off-centre ball measure against references: from above, `h(u)/(1 + u·c)` over
    /// sampled directions; from below, every point of `k·(c + B)` on sampled directions
    /// must be inside the GWS, checked with the task measure (which is certified).
    #[test]
    fn ball_quality_against_references(seed in any::<u64>(), cx in -0.5f64..0.5, ct in -0.5f64..0.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let c = Wrench::new(cx, 0.0, 0.0, 0.0, ct, 0.0);
        let r = ball_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &c, &QualityConfig::default()).unwrap();
        prop_assume!(r.quality.is_force_closure());
        let Quality::ForceClosure(b) = r.quality else { unreachable!() };
        prop_assert!(b.gap() <= 1e-3 * b.upper + 1e-9);
        let mut above = f64::INFINITY;
        for _ in 0..5000 {
            let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            above = above.min(gws.support(&u).0 / (1.0 + u.dot(&c)));
        }
        prop_assert!(b.lower <= above * (1.0 + 1e-9), "{:?} above {}", b, above);
        // k·(c + u) for unit u must be in the GWS: its task scale is at least 1.
        let tasks: Vec<Wrench> = (0..20).map(|_| (c + Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize()) * b.lower).collect();
        let t = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &tasks, &QualityConfig::default()).unwrap();
        prop_assert!(t.bounds.upper >= 1.0 - 1e-9, "{:?}", t.bounds);
    }

    /// A linear map of the GWS: the sphere measure of `L·GWS` equals that of the GWS
    /// when `L` is a rotation, and scales with a uniform scaling.
    #[test]
    fn mapped_support_is_consistent(seed in any::<u64>(), scale in 0.5f64..2.0) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let q = sphere_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &QualityConfig::default()).unwrap().quality.bounds();
        let l = nalgebra::Matrix6::identity() * scale;
        let mapped = Mapped::new(&gws, l);
        let initial: Vec<Wrench> = gws.edge_wrenches(4, EdgeConvention::UnitNorm).iter().map(|w| l * w).collect();
        let m = sphere_quality(&mapped, initial, &QualityConfig::default()).unwrap().quality.bounds();
        prop_assert!(m.lower <= scale * q.upper * (1.0 + 1e-9) && scale * q.lower <= m.upper * (1.0 + 1e-9), "{:?} vs {:?} × {}", m, q, scale);
    }
}

#[test]
fn every_task_bound_is_certified() {
    // Regression: the lazy refresh of task rays once searched too few new facets and
    // gave lower bounds above the true scale. Check every task's lower bound against a
    // sampled upper bound of its own.
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for _ in 0..4 {
        let grasp = sphere_grasp(&mut rng, 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let tasks: Vec<Wrench> = (0..60).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let tq = task_quality(
            &gws,
            gws.edge_wrenches(4, EdgeConvention::UnitNorm),
            &tasks,
            &QualityConfig { rel_tol: 1e-6, ..QualityConfig::default() },
        )
        .unwrap();
        let dirs: Vec<(Wrench, f64)> = (0..4000)
            .map(|_| {
                let u = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
                (u, gws.support(&u).0)
            })
            .collect();
        for (t, b) in tasks.iter().zip(&tq.per_task) {
            let above =
                dirs.iter().filter(|(u, _)| u.dot(t) > 0.0).map(|(u, h)| h / u.dot(t)).fold(f64::INFINITY, f64::min);
            assert!(b.lower <= above * (1.0 + 1e-9), "{b:?} above sampled {above}");
        }
    }
}

/// Three contacts on one face with the same normal lie on the boundary of force closure
/// (the GWS touches the origin along −n): no goal may call them force closure. Found
/// when the planner's cone heuristic was checked against the exact test on `cone2.obj`.
#[test]
fn contacts_on_one_face_are_not_force_closure_for_any_goal() {
    let down = [0.0, 0.0, -1.0];
    let grasp = Grasp::new(vec![
        c([-0.015263111644037135, -0.03926661171989081, 0.0], down),
        c([0.03988785845854282, -0.011290301826476608, 0.0], down),
        c([0.02541585045384498, 0.02448771113755964, 0.0], down),
    ])
    .unwrap();
    let r = TorqueReference::new([0.0, 0.0, 0.00625], 0.05).unwrap();
    for goal in [Goal::Value, Goal::ForceClosure, Goal::Threshold(0.0)] {
        let e = SphereEvaluator::new(mu(0.5), r, Method::Exact)
            .unwrap()
            .with_config(QualityConfig { goal, ..QualityConfig::default() });
        let q = e.try_quality(&grasp).unwrap().quality;
        assert!(!q.is_force_closure(), "{goal:?}: {q:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(64), ..ProptestConfig::default() })]

    /// Wolfe's force-closure decision against the hull algorithm run to convergence: the
    /// same verdict wherever both decide, and bounds that bracket the converged value.
    #[test]
    fn wolfe_force_closure_agrees_with_the_hull(seed in any::<u64>(), k in 2usize..6, mu_v in 0.1f64..1.5, cx in -0.5f64..0.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let gws = GraspWrenchSpace::new(&grasp, mu(mu_v), &reference());
        let initial = gws.edge_wrenches(4, EdgeConvention::UnitNorm);
        let c = Wrench::new(cx, 0.0, 0.0, 0.0, 0.0, 0.0);
        let full = ball_quality(&gws, initial.clone(), &c, &QualityConfig { rel_tol: 1e-6, ..QualityConfig::default() }).unwrap();
        let Some(fast) = closure::force_closure(&gws, &initial, &c, quality::DEFAULT_ZERO_SUPPORT) else {
            return Ok(());
        };
        match (fast.quality, full.quality) {
            (Quality::ForceClosure(f), Quality::ForceClosure(h)) => {
                prop_assert!(f.lower <= h.upper * (1.0 + 1e-9) && h.lower <= f.upper * (1.0 + 1e-9), "{:?} vs {:?}", f, h);
            }
            (Quality::NotForceClosure(w), Quality::NotForceClosure(_)) => {
                prop_assert!(w.support <= quality::DEFAULT_ZERO_SUPPORT);
                prop_assert!((gws.support(&w.direction).0 - w.support).abs() <= 1e-12);
            }
            // The hull could not decide: any certified verdict of Wolfe's is allowed.
            (_, Quality::Undecided(_)) => {}
            (f, h) => prop_assert!(false, "Wolfe {:?}, hull {:?}", f, h),
        }
    }
}

#[test]
fn wolfe_decides_most_random_grasps() {
    // The fast path must be the usual one: on random sphere grasps it decides at least
    // 95 % by itself.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut decided, mut fc, n) = (0, 0, 400);
    for i in 0..n {
        let grasp = sphere_grasp(&mut rng, 3 + i % 3);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        if let Some(r) =
            closure::force_closure(&gws, &gws.edge_wrenches(4, EdgeConvention::UnitNorm), &Wrench::zeros(), 1e-12)
        {
            decided += 1;
            fc += r.quality.is_force_closure() as usize;
        }
    }
    println!("Wolfe decided {decided} of {n} ({fc} force closure)");
    assert!(decided * 100 >= 95 * n, "{decided} of {n}");
    assert!(fc > n / 4 && fc < decided, "both verdicts occur: {fc}");
}

proptest! {
    /// The Cholesky shortcut of `null_direction` never hides a null direction: it agrees
    /// with the eigenvalue rule on full, exactly deficient and nearly deficient spans,
    /// applied to the points with their torques scaled to weigh as much as their forces;
    /// so the decision does not change when every torque is scaled by `10^e` (a torque
    /// length λ off by that factor).
    #[test]
    fn null_direction_agrees_with_the_eigenvalue_rule(
        seed in any::<u64>(),
        kind in 0usize..4,
        count in 3usize..20,
        e in -8i32..=8,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // A random 5-D subspace; points in it, then lifted off it by 0, 1e-9 or 1e-5.
        let basis: Vec<Wrench> = (0..5).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let lift = [1.0, 0.0, 1e-9, 1e-5][kind];
        let points: Vec<Wrench> = (0..count)
            .map(|_| {
                let inside: Wrench = basis.iter().map(|b| b * rng.random_range(-1.0..1.0)).sum();
                let off = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0));
                inside + off * lift
            })
            .collect();
        let c = 10f64.powi(e);
        let scaled: Vec<Wrench> = points.iter().map(|w| Wrench::from_fn(|i, _| if i < 3 { w[i] } else { c * w[i] })).collect();
        let rank_tol = quality::DEFAULT_RANK_TOL;
        // The reference: balance the blocks' sums of squares over the points, then the
        // eigenvalue rule on Σ w wᵀ.
        let block = |ws: &[Wrench], r: std::ops::Range<usize>| ws.iter().map(|w| r.clone().map(|i| w[i] * w[i]).sum::<f64>()).sum::<f64>();
        let beta = (block(&scaled, 0..3) / block(&scaled, 3..6)).sqrt();
        let balanced: Vec<Wrench> = scaled.iter().map(|w| Wrench::from_fn(|i, _| if i < 3 { w[i] } else { beta * w[i] })).collect();
        let gram: nalgebra::Matrix6<f64> = balanced.iter().map(|w| w * w.transpose()).sum();
        let eig = nalgebra::SymmetricEigen::new(gram);
        let deficient = eig.eigenvalues.min() <= rank_tol * eig.eigenvalues.max();
        let found = quality::null_direction(&scaled, rank_tol);
        prop_assert_eq!(found.is_some(), deficient, "eigenvalues {:?}", eig.eigenvalues);
        // Far from the threshold, the torque scale does not change the decision.
        if kind < 3 {
            prop_assert_eq!(found.is_some(), quality::null_direction(&points, rank_tol).is_some());
        }
        if let Some(u) = found {
            // The direction is (nearly) orthogonal to every point.
            let scale = scaled.iter().map(|w| w.norm()).fold(0.0, f64::max);
            prop_assert!(scaled.iter().all(|w| u.dot(w).abs() <= 1e-4 * scale));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Force closure does not depend on the torque length: over λ from 10⁻⁶ to 10⁶ times
    /// the grasp's radius (the whole range the lever-ratio check accepts), both the hull-free test and the hull give the verdict they
    /// give at λ = radius (grasps whose Q there is below 1e-3 N are left out: at the
    /// extremes their Q may fall below the zero tolerance).
    #[test]
    fn force_closure_does_not_depend_on_the_torque_length(seed in any::<u64>(), k in 2usize..6, e in -6i32..=6) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let verdict = |lambda: f64, goal: Goal| {
            let r = TorqueReference::new([0.0; 3], lambda).unwrap();
            let eval = SphereEvaluator::new(mu(0.5), r, Method::Exact).unwrap();
            let q = eval.with_config(QualityConfig { goal, ..QualityConfig::default() }).try_quality(&grasp).unwrap().quality;
            (q.is_force_closure(), matches!(q, Quality::NotForceClosure(_)), q.bounds().lower)
        };
        let (fc, nfc, lower) = verdict(RADIUS, Goal::Value);
        prop_assume!(nfc || (fc && lower > 1e-3));
        // Nudged inside the accepted range at its ends.
        let lambda = RADIUS * 10f64.powi(e) * (1.0 - 1e-3 * e.signum() as f64);
        for goal in [Goal::Value, Goal::ForceClosure] {
            let (fc2, nfc2, _) = verdict(lambda, goal);
            prop_assert_eq!((fc2, nfc2), (fc, nfc), "λ = {}, {:?}", lambda, goal);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(25), ..ProptestConfig::default() })]

    /// Balancing changes the hull's coordinates, not the measure: with every grasp's hull
    /// built on balanced coordinates (`balance_limit` = 1) and with none balanced (∞),
    /// over lever ratios 10⁻⁴ to 10⁴ and off-centre balls, the verdicts agree and the
    /// certified intervals overlap.
    #[test]
    fn balancing_does_not_change_the_measure(
        seed in any::<u64>(), k in 3usize..6, e in -4.0f64..4.0, cf in -0.4f64..0.4, ct in -0.4f64..0.4,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let reference = TorqueReference::new([0.0; 3], RADIUS * 10f64.powf(-e)).unwrap();
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference);
        let center = Wrench::new(cf, 0.0, 0.0, 0.0, 0.0, ct);
        let run = |limit: f64| {
            let config = QualityConfig { balance_limit: limit, ..QualityConfig::default() };
            ball_quality(&gws, gws.initial_wrenches(), &center, &config).unwrap().quality
        };
        let (a, b) = (run(1.0), run(f64::INFINITY));
        prop_assert_eq!(a.is_force_closure(), b.is_force_closure(), "{:?} against {:?}", a, b);
        prop_assert_eq!(matches!(a, Quality::NotForceClosure(_)), matches!(b, Quality::NotForceClosure(_)));
        if let (Quality::ForceClosure(a), Quality::ForceClosure(b)) = (a, b) {
            prop_assert!(a.lower <= b.upper * (1.0 + 1e-12) && b.lower <= a.upper * (1.0 + 1e-12), "{:?} {:?}", a, b);
            prop_assert!(QualityConfig::default().converged(a.lower, a.upper), "{:?}", a);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(24), ..ProptestConfig::default() })]

    /// The trace of a run: one step per iteration, bounds that only tighten, the report's
    /// bounds at the last step, work that grows by each insertion's facets, and a looser
    /// run as a prefix of a tighter one.
    #[test]
    fn the_trace_is_the_run(seed in any::<u64>(), k in 3usize..6) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let initial = gws.edge_wrenches(4, EdgeConvention::UnitNorm);
        let trace = |rel_tol: f64| {
            let mut steps = Vec::new();
            let config = QualityConfig { rel_tol, ..QualityConfig::default() };
            let r = ball_quality_traced(&gws, initial.clone(), &Wrench::zeros(), &config, &mut |s| steps.push(*s)).unwrap();
            (r, steps)
        };
        let (loose, coarse) = trace(1e-2);
        let (tight, fine) = trace(1e-4);
        prop_assume!(tight.quality.is_force_closure());
        prop_assert_eq!(loose.quality.bounds(), sphere_quality(&gws, initial.clone(), &QualityConfig { rel_tol: 1e-2, ..QualityConfig::default() }).unwrap().quality.bounds());
        for (r, steps) in [(&loose, &coarse), (&tight, &fine)] {
            prop_assert_eq!(steps.len(), r.iterations + 1);
            let last = steps.last().unwrap();
            prop_assert_eq!((last.lower, last.upper), (r.quality.bounds().lower, r.quality.bounds().upper));
            prop_assert_eq!(last.n_facets, r.n_facets);
            for (i, w) in steps.windows(2).enumerate() {
                prop_assert_eq!(w[1].iteration, i + 1);
                prop_assert!(w[1].lower >= w[0].lower && w[1].upper <= w[0].upper, "{:?}", w);
                // Each insertion creates at least the facets the hull gained.
                prop_assert!(w[1].created - w[0].created >= w[1].n_facets.saturating_sub(w[0].n_facets), "{:?}", w);
                prop_assert!(w[1].created > w[0].created, "{:?}", w);
            }
        }
        prop_assert!(coarse.len() <= fine.len());
        prop_assert_eq!(&fine[..coarse.len()], &coarse[..]);
    }
}

#[test]
fn any_finite_input_gets_a_consistent_answer_or_a_typed_error() {
    // Whatever finite numbers a caller gives (grasps of one to six contacts at scales
    // from 10⁻³⁰⁰ to 10³⁰⁰ m, contacts spread over up to 10⁴ or over 10⁶⁰⁰ of that,
    // normals with components of wildly different size, μ from 10⁻⁶ to 10⁶, λ within
    // 10⁻⁸ to 10⁸ of the scale, point contacts or soft fingers, exact and linearised
    // methods), the measure returns and
    // never panics, and what it returns is consistent: a typed error, or bounds with
    // `0 ≤ lower ≤ upper` (`lower` above `zero_support` for force closure), or a witness
    // of no force closure, a unit direction whose support is at most `zero_support` and
    // its rounding allowance. A NaN or infinity inside the computation would break one
    // of these.
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut errors, mut nfc, mut fc, mut undecided, mut refused, mut tasks_checked) = (0, 0, 0, 0, 0, 0);
    let mut unresisted = 0;
    for case in 0..3000 {
        let scale = 10f64.powi(rng.random_range(-300..=300));
        let spread = if rng.random_bool(0.9) { rng.random_range(0..=4) } else { 300 };
        let k = rng.random_range(1..=6);
        let contacts = crate::testing::wild_contacts(&mut rng, k, scale, spread, if spread > 4 { 300 } else { 1 });
        // A normal that cannot be normalised is refused by the type, with a typed error.
        let Ok(contacts) = contacts else {
            refused += 1;
            continue;
        };
        let grasp = Grasp::new(contacts).unwrap();
        let lambda = (scale * 10f64.powi(rng.random_range(-8..=8))).clamp(1e-300, 1e300);
        let reference = TorqueReference::new([0.0; 3], lambda).unwrap();
        let method = match rng.random_range(0..4) {
            0 => Method::L1 { edges: 4, convention: EdgeConvention::UnitNorm },
            1 => Method::Linf { edges: 4, convention: EdgeConvention::UnitNorm },
            _ => Method::Exact,
        };
        // A third of the cases with soft fingers, γ/λ from 10⁻⁸ to 10⁷ (past 10⁶ a typed
        // error).
        let torsion =
            if rng.random_bool(0.3) { (lambda * 10f64.powf(rng.random_range(-8.0..7.0))).min(1e300) } else { 0.0 };
        let friction = Friction::soft(10f64.powf(rng.random_range(-6.0..6.0)), torsion).unwrap();
        let eval = SphereEvaluator::new(friction, reference, method).unwrap();
        let what = format!("case {case}: {grasp:?}, λ {lambda:e}, {friction:?}, {method:?}");
        // The task measure's verdict: a grasp proved force closure resists every task.
        let mut task_verdict = None;
        if method == Method::Exact && rng.random_bool(0.3) {
            // The task measure on the same grasp, as `grasp quality --tws wrenches` runs it.
            let tasks: Vec<Wrench> = (0..rng.random_range(1..=3))
                .map(|_| Wrench::from_fn(|_, _| crate::testing::wide(&mut rng, spread)))
                .collect();
            let gws = GraspWrenchSpace::new(&grasp, friction, &reference);
            let result = gws.check_scale().and_then(|()| {
                let initial = gws.initial_wrenches();
                task_quality(&gws, initial, &tasks, &QualityConfig::default())
            });
            match result {
                Err(e) => assert!(!e.to_string().is_empty(), "{what}, tasks {tasks:?}"),
                Ok(t) => {
                    for b in t.per_task.iter().chain([&t.bounds]) {
                        assert!(b.lower.is_finite() && b.lower >= 0.0 && b.lower <= b.upper, "{what}: {t:?}");
                    }
                    if let Some(Unresisted { task, witness: w }) = t.unresisted {
                        // A witness of the grasp's own wrench space, with `u·t > 0`.
                        let (u, tt) = (w.direction, tasks[task]);
                        assert!((u.norm() - 1.0).abs() < 1e-9 && u.dot(&tt) > 0.0, "{what}: {t:?}");
                        let radius: f64 = grasp
                            .contacts()
                            .iter()
                            .map(|c| 1.0 + 3.0 * c.point().coords.amax() / lambda + torsion / lambda)
                            .sum();
                        let (h, _) = gws.support(&u);
                        assert!(h <= w.support + quality::POINT_ROUNDING * radius, "{what}: {t:?}, support {h:e}");
                        assert!(
                            t.per_task[task].upper <= w.support / u.dot(&tt) * (1.0 + 1e-9),
                            "{what}: {t:?}, tasks {tasks:?}"
                        );
                        unresisted += 1;
                    }
                    task_verdict = t.resists();
                    tasks_checked += 1;
                }
            }
        }
        match eval.try_quality(&grasp) {
            Err(e) => {
                assert!(!e.to_string().is_empty(), "{what}");
                errors += 1;
            }
            Ok(r) => match r.quality {
                Quality::NotForceClosure(w) => {
                    // At most `zero_support` plus the rounding allowance, a multiple of
                    // the set's radius (unit forces at lever arms `‖p‖/λ ≤ 3 max|p_i|/λ`,
                    // which does not underflow, and a soft finger's moment γ/λ).
                    let radius: f64 = grasp
                        .contacts()
                        .iter()
                        .map(|c| 1.0 + 3.0 * c.point().coords.amax() / lambda + torsion / lambda)
                        .sum();
                    let allowance = quality::POINT_ROUNDING * radius;
                    assert!(w.support <= quality::DEFAULT_ZERO_SUPPORT + allowance, "{what}: {r:?}");
                    assert!((w.direction.norm() - 1.0).abs() < 1e-9, "{what}: {r:?}");
                    nfc += 1;
                }
                Quality::ForceClosure(b) | Quality::Undecided(b) => {
                    assert!(b.lower.is_finite() && b.lower >= 0.0 && b.lower <= b.upper, "{what}: {r:?}");
                    if r.quality.is_force_closure() {
                        assert!(b.lower > quality::DEFAULT_ZERO_SUPPORT, "{what}: {r:?}");
                        assert_ne!(task_verdict, Some(false), "{what}: {r:?}");
                        fc += 1;
                    } else {
                        undecided += 1;
                    }
                }
            },
        }
    }
    println!(
        "{errors} errors, {nfc} not force closure, {fc} force closure, {undecided} undecided, {refused} refused; \
         {tasks_checked} task measures, {unresisted} with a task proved unresisted"
    );
    // Every kind of answer was met, so the checks above were exercised.
    assert!(
        errors >= 50 && nfc >= 50 && fc >= 50 && refused >= 10 && tasks_checked >= 50 && unresisted >= 10,
        "{errors} {nfc} {fc} {refused} {unresisted}"
    );
}

#[test]
fn task_bounds_are_consistent_at_every_lever_ratio() {
    // Random grasps of 3 to 5 contacts on the unit sphere (half of them with normals
    // pointing anywhere, so many are not force closure), μ from 0.03 to 3, and three
    // random task wrenches each, at lever ratios 1 and 10⁵: every task's bounds must
    // hold together, `lower ≤ upper`. Two bugs broke this: a search among the new facets
    // for a ray that leaves at the origin (case 481 at ratio 1, a lower bound of 0.18 for
    // a task the grasp cannot resist), and the same search where rounding
    // leaves the hull not quite convex (7 in 400 at 10⁵, lower bounds up to 50 % high).
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for (d, cases) in [(0, 500), (5, 400)] {
        let mut checked = 0;
        for case in 0..cases {
            let k = rng.random_range(3..=5);
            let contacts: Vec<Contact> = (0..k)
                .map(|_| {
                    let (v, n) = (unit(&mut rng), unit(&mut rng));
                    Contact::new(v, if rng.random_bool(0.5) { v } else { n }).unwrap()
                })
                .collect();
            let grasp = Grasp::new(contacts).unwrap();
            let reference = TorqueReference::new([0.0; 3], 10f64.powi(-d)).unwrap();
            let friction = mu(10f64.powf(rng.random_range(-1.5..0.5)));
            let gws = GraspWrenchSpace::new(&grasp, friction, &reference);
            let tasks: Vec<Wrench> = (0..3).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
            let initial = gws.initial_wrenches();
            let t = task_quality(&gws, initial, &tasks, &QualityConfig::default()).unwrap();
            for (j, b) in t.per_task.iter().enumerate() {
                assert!(
                    b.lower <= b.upper * (1.0 + 1e-9),
                    "lever 1e{d}, case {case}, task {j}: {b:?} ({grasp:?}, {friction:?})"
                );
            }
            checked += 1;
        }
        assert_eq!(checked, cases);
    }
}

#[test]
fn balanced_coordinates_keep_the_measure_converging_at_every_lever_ratio() {
    // 4-contact grasps on a sphere about r, μ = 0.5, at lever ratios 10⁵ and 300, where
    // torques/λ are that much larger than the forces, and 10⁻⁶, where they are smaller.
    // On the hull built from the unbalanced wrenches (`balance_limit` = ∞, the old
    // behaviour) the refinement stalled short of its tolerance for 6 in 762 force-closure
    // grasps at 10⁵. Balanced, every force-closure value must meet the tolerance, every
    // certified interval must overlap the unbalanced one, and every not-force-closure
    // witness must be a unit direction whose support, evaluated again, is zero. The
    // task measure is balanced the same way: its intervals must overlap too.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let plain = QualityConfig { balance_limit: f64::INFINITY, ..QualityConfig::default() };
    let balanced = QualityConfig::default();
    let friction = mu(0.5);
    let mut stalled = 0;
    for (ratio, cases) in [(1e5, 400), (300.0, 100), (1e-6, 100)] {
        let reference = TorqueReference::new([0.0; 3], RADIUS / ratio).unwrap();
        let mut fc = 0;
        for case in 0..cases {
            let grasp = sphere_grasp(&mut rng, 4);
            let gws = GraspWrenchSpace::new(&grasp, friction, &reference);
            let initial = gws.initial_wrenches();
            if case < 100 {
                // The task measure, balanced and not, on three random task wrenches.
                let tasks: Vec<Wrench> = (0..3).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
                let a = task_quality(&gws, initial.clone(), &tasks, &balanced).unwrap();
                let b = task_quality(&gws, initial.clone(), &tasks, &plain).unwrap();
                for (j, (a, b)) in a.per_task.iter().zip(&b.per_task).enumerate() {
                    let what = format!("ratio {ratio:e}, case {case}, task {j}: {a:?} {b:?}");
                    assert!(a.lower <= b.upper * (1.0 + 1e-12) && b.lower <= a.upper * (1.0 + 1e-12), "{what}");
                }
                // Converged, or stopped at the hull's resolution: within twice `abs_tol`
                // in N along the longest task wrench (at ratio 10⁻⁶ the scales are about
                // 10⁻⁸ and 12 of these 100 stop there, 0.6–1.1·10⁻⁹ apart).
                let longest = tasks.iter().map(|t| t.norm()).fold(0.0, f64::max);
                let gap = (a.bounds.upper - a.bounds.lower) * longest;
                assert!(a.resists() == Some(false) || a.converged || gap <= 2.0 * balanced.abs_tol, "{a:?}");
            }
            let c = Wrench::new(0.3, 0.0, 0.0, 0.0, -0.2, 0.0);
            for center in [Wrench::zeros(), c] {
                let what = format!("ratio {ratio:e}, case {case}, centre {:?}", center.as_slice());
                let a = ball_quality(&gws, initial.clone(), &center, &balanced).unwrap().quality;
                let b = ball_quality(&gws, initial.clone(), &center, &plain).unwrap().quality;
                match (a, b) {
                    (Quality::ForceClosure(a), Quality::ForceClosure(b)) => {
                        assert!(balanced.converged(a.lower, a.upper), "{what}: {a:?}");
                        assert!(
                            a.lower <= b.upper * (1.0 + 1e-12) && b.lower <= a.upper * (1.0 + 1e-12),
                            "{what}: {a:?} {b:?}"
                        );
                        stalled += usize::from(!plain.converged(b.lower, b.upper));
                        fc += 1;
                    }
                    (Quality::NotForceClosure(w), Quality::NotForceClosure(_)) => {
                        assert!((w.direction.norm() - 1.0).abs() < 1e-12, "{what}: {w:?}");
                        let again = gws.support(&w.direction).0;
                        assert!(again <= quality::DEFAULT_ZERO_SUPPORT, "{what}: {w:?}, support {again:e}");
                    }
                    (a, b) => assert!(
                        // A verdict the plain hull left undecided may be decided.
                        matches!(b, Quality::Undecided(_)) && !matches!(a, Quality::Undecided(_)),
                        "{what}: {a:?} against {b:?}"
                    ),
                }
            }
        }
        assert!(fc >= cases, "ratio {ratio:e}: only {fc} force-closure values");
    }
    println!("{stalled} unbalanced runs stalled short of the tolerance");
}

#[test]
fn the_l1_baseline_is_tight_at_every_lever_ratio() {
    // The L1 baseline is one full hull of the 4k edge wrenches (m = 8): a polytope, so its
    // certified bounds should meet to the rounding allowance. Unbalanced, that allowance
    // is relative to the largest coordinate, and at lever ratio 10⁻⁶ (torques/λ a
    // millionth of the forces, Q about 10⁻⁹ N) the bounds were up to 0.4 % apart; on
    // balanced coordinates, with each facet's own `‖D n‖` and the rounding of the
    // support along the small block, they must meet to 10⁻⁸ at every ratio, and overlap
    // the unbalanced interval.
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let method = Method::L1 { edges: 8, convention: EdgeConvention::UnitNorm };
    for ratio in [1e-6, 1e-3, 1e3, 1e5] {
        let reference = TorqueReference::new([0.0; 3], RADIUS / ratio).unwrap();
        let mut fc = 0;
        for case in 0..60 {
            let grasp = sphere_grasp(&mut rng, 4);
            let eval = SphereEvaluator::new(mu(0.5), reference, method).unwrap();
            let plain = eval.with_config(QualityConfig { balance_limit: f64::INFINITY, ..QualityConfig::default() });
            let (a, b) = (eval.try_quality(&grasp).unwrap().quality, plain.try_quality(&grasp).unwrap().quality);
            assert_eq!(a.is_force_closure(), b.is_force_closure(), "ratio {ratio:e}, case {case}: {a:?} {b:?}");
            if let (Quality::ForceClosure(a), Quality::ForceClosure(b)) = (a, b) {
                assert!(a.gap() <= 1e-8 * a.upper, "ratio {ratio:e}, case {case}: {a:?}");
                assert!(a.lower <= b.upper * (1.0 + 1e-12) && b.lower <= a.upper * (1.0 + 1e-12), "{a:?} {b:?}");
                fc += 1;
            }
        }
        assert!(fc >= 30, "ratio {ratio:e}: {fc}");
    }
}

/// A witness's support is a bound on the true support along its direction, not only
/// the computed one: the sets lie on a hyperplane through the origin (the rank test's
/// witness, and the full-hull baseline's) or on one side of it with the origin on their
/// boundary (the hull loop's witness), so their support along the computed direction is
/// zero up to rounding and of either sign. (Wolfe's test, which adds the same allowance,
/// starts at the origin here and hands these sets to the hull: its witnesses are those
/// of sets that miss the origin, whose support is not zero.)
#[test]
fn a_witness_support_bounds_the_support_computed_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut witnesses = 0;
    let mut check = |w: Witness, points: &[Wrench], what: &str| {
        // In twice the working precision, exact to about ε² of its size.
        let exact =
            points.iter().map(|p| hull::dot2(&w.direction.into(), &(*p).into())).fold(f64::NEG_INFINITY, f64::max);
        assert!(w.support >= exact, "{what}: support {:e} below the exact {exact:e}", w.support);
        // Above it by the rounding allowance at most (of the largest coordinate met).
        let largest = points.iter().map(|p| p.amax()).fold(0.0, f64::max);
        assert!(
            w.support - exact <= 2.0 * POINT_ROUNDING * largest,
            "{what}: support {:e}, exact {exact:e}",
            w.support
        );
        // The computed value is at most `zero_support` (1e-12 N); the allowance is small.
        assert!(w.support <= 1e-12 + POINT_ROUNDING * 10.0, "{what}: {w:?}");
        witnesses += 1;
    };
    for trial in 0..200 {
        let a = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let on_plane = |rng: &mut ChaCha8Rng| {
            let p = Wrench::from_fn(|_, _| rng.random_range(-3.0..3.0));
            p - a * a.dot(&p)
        };
        // Flat: 14 points on the plane.
        let flat: Vec<Wrench> = (0..14).map(|_| on_plane(&mut rng)).collect();
        let q = sphere_quality(&Points(flat.clone()), flat.clone(), &QualityConfig::default()).unwrap().quality;
        let Quality::NotForceClosure(w) = q else { panic!("trial {trial}, flat: {q:?}") };
        check(w, &flat, "rank test");
        let q = full_hull_quality(&flat, &QualityConfig::default()).unwrap().quality;
        let Quality::NotForceClosure(w) = q else { panic!("trial {trial}, flat, full hull: {q:?}") };
        check(w, &flat, "full hull, rank test");
        // One-sided: the plane's points and the origin, and points on the side of a.
        let mut sided = flat.clone();
        sided.push(Wrench::zeros());
        sided.extend((0..6).map(|_| on_plane(&mut rng) + a * rng.random_range(0.5..2.0)));
        for goal in [Goal::Value, Goal::ForceClosure] {
            let config = QualityConfig { goal, ..QualityConfig::default() };
            match sphere_quality(&Points(sided.clone()), sided.clone(), &config).map(|r| r.quality) {
                Ok(Quality::NotForceClosure(w)) => check(w, &sided, &format!("one-sided, {goal:?}")),
                Ok(Quality::Undecided(b)) if b.lower <= 0.0 => {}
                other => panic!("trial {trial}, one-sided, {goal:?}: {other:?}"),
            }
        }
        // Strictly on one side, away from the origin, at scales from 10⁻⁶ to 10⁶: Wolfe's
        // test finds the witness itself when only force closure is asked for.
        let scale = 10f64.powi(3 * (trial % 5) - 6);
        let away: Vec<Wrench> = (0..8).map(|_| (on_plane(&mut rng) + a * rng.random_range(0.5..2.0)) * scale).collect();
        for goal in [Goal::Value, Goal::ForceClosure] {
            let config = QualityConfig { goal, ..QualityConfig::default() };
            let q = sphere_quality(&Points(away.clone()), away.clone(), &config).unwrap().quality;
            let Quality::NotForceClosure(w) = q else { panic!("trial {trial}, away, {goal:?}: {q:?}") };
            check(w, &away, &format!("away, {goal:?}"));
        }
    }
    assert!(witnesses >= 1000, "{witnesses} witnesses");
}

/// A task wrench the grasp cannot push along at all is proved unresisted, with a
/// witness along which the grasp's own GWS (not a mapped one) reaches at most the
/// witness's support, and a certified bound `s ≤ support/(u·t)` on that task's scale:
/// for a full-rank GWS with the origin on its boundary (found by the ray loop), for a
/// GWS in a hyperplane (the rank shortcut), and with balanced coordinates (torque length
/// 100 m, so the witness is mapped back). A force-closure grasp resists every task.
#[test]
fn a_task_the_grasp_cannot_push_along_is_proved_unresisted() {
    let r = RADIUS;
    let (s, z) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    // Four fingers on the upper cap: every force points down, none can push up.
    let cap = Grasp::new(
        (0..4)
            .map(|i| {
                let a = i as f64 * std::f64::consts::FRAC_PI_2;
                let n = [s * a.cos(), s * a.sin(), z];
                c(n.map(|x| x * r), n)
            })
            .collect(),
    )
    .unwrap();
    // Two antipodal fingers: no torque about their line.
    let pinch = Grasp::new(vec![c([r, 0.0, 0.0], [1.0, 0.0, 0.0]), c([-r, 0.0, 0.0], [-1.0, 0.0, 0.0])]).unwrap();
    let tasks: Vec<Wrench> = (0..12).map(|i| Wrench::ith(i % 6, if i < 6 { 1.0 } else { -1.0 })).collect();
    let cfg = QualityConfig::default();
    for (name, grasp, length) in [("cap", &cap, r), ("pinch", &pinch, r), ("cap, λ = 100 m", &cap, 100.0)] {
        let gws = GraspWrenchSpace::new(grasp, mu(0.5), &TorqueReference::new([0.0; 3], length).unwrap());
        let initial = gws.edge_wrenches(4, EdgeConvention::UnitNorm);
        let tq = task_quality(&gws, initial, &tasks, &cfg).unwrap();
        assert_eq!(tq.resists(), Some(false), "{name}: {tq:?}");
        let Some(Unresisted { task, witness }) = tq.unresisted else { unreachable!() };
        let (u, t) = (witness.direction, tasks[task]);
        assert!((u.norm() - 1.0).abs() < 1e-12, "{name}: {u:?}");
        assert!(u.dot(&t) > 0.0, "{name}: u·t = {}", u.dot(&t));
        let (_, point) = gws.support(&u);
        let exact = hull::dot2(&u.into(), &point.into());
        assert!(exact <= witness.support && witness.support <= 1e-12, "{name}: support {exact:e}, {witness:?}");
        let b = tq.per_task[task];
        assert!(b.lower <= b.upper && b.upper <= witness.support / u.dot(&t) * (1.0 + 1e-9), "{name}: {b:?}");
        // The largest wrench along the task the grasp can apply: zero, to tolerance.
        assert!(b.upper * t.norm() <= 2e-12, "{name}: {b:?}");
        assert!(tq.bounds.upper <= b.upper && tq.bounds.lower <= tq.bounds.upper, "{name}: {:?}", tq.bounds);
    }
    let s = r / 3f64.sqrt();
    let dirs = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
    let tetrahedral = Grasp::new(dirs.iter().map(|d| c(d.map(|x| x * s), *d)).collect()).unwrap();
    let gws = GraspWrenchSpace::new(&tetrahedral, mu(0.5), &reference());
    let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &tasks, &cfg).unwrap();
    assert_eq!((tq.resists(), tq.unresisted), (Some(true), None), "{tq:?}");
}

/// A set of rank below 6 is measured in its own span for the task wrenches that lie in
/// it, against closed forms: two antipodal fingers (rank 5) lift `2μ/√(1+μ²)` N with no
/// torque, push 1 N along their line, and twist about an axis across it; one finger
/// (rank 3) pushes a unit force anywhere in its cone. (These were left at the trivial
/// bounds [0, ∞).) A task wrench off the span is still proved unresisted.
#[test]
fn a_set_in_a_hyperplane_is_measured_in_it() {
    let r = RADIUS;
    let pinch = Grasp::new(vec![c([r, 0.0, 0.0], [1.0, 0.0, 0.0]), c([-r, 0.0, 0.0], [-1.0, 0.0, 0.0])]).unwrap();
    let finger = Grasp::new(vec![c([r, 0.0, 0.0], [1.0, 0.0, 0.0])]).unwrap();
    let cfg = QualityConfig::default();
    for m in [0.2f64, 0.5, 1.0, 2.0] {
        let lift = 2.0 * m / (1.0 + m * m).sqrt();
        let w = |f: [f64; 3], t: [f64; 3]| Wrench::new(f[0], f[1], f[2], t[0] / r, t[1] / r, t[2] / r);
        // Torque about y, 0.01 N·m: opposite tangential forces of at most μ/√(1+μ²) N.
        let cases = [
            (&pinch, w([0.0, 0.0, -1.0], [0.0; 3]), lift),
            (&pinch, w([1.0, 0.0, 0.0], [0.0; 3]), 1.0),
            (&pinch, w([0.0; 3], [0.0, 0.01, 0.0]), lift * r / 0.01),
            (&finger, w([-1.0, 0.1, 0.0], [0.0, 0.0, 0.1 * r]), 1.0 / 1.01f64.sqrt()),
            (&finger, w([-2.0, 0.0, 0.0], [0.0; 3]), 0.5),
        ];
        for (i, (grasp, t, exact)) in cases.into_iter().enumerate() {
            let gws = GraspWrenchSpace::new(grasp, mu(m), &reference());
            let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &[t], &cfg).unwrap();
            let b = tq.bounds;
            assert!(
                b.lower <= exact * (1.0 + 1e-9) && exact <= b.upper * (1.0 + 1e-9),
                "μ {m}, case {i}: {b:?} vs {exact}"
            );
            assert!(cfg.converged(b.lower, b.upper) && tq.resists() == Some(true), "μ {m}, case {i}: {tq:?}");
            // The counts are those of the hull the task was measured on, in its span.
            assert!(tq.n_vertices > 6 && tq.n_facets > 6, "μ {m}, case {i}: {tq:?}");
        }
        // The force tasks' values do not depend on the torque length: at λ = r/100,
        // where the torques are 100 times the forces, they are the same.
        let short = TorqueReference::new([0.0; 3], r / 100.0).unwrap();
        let gws = GraspWrenchSpace::new(&pinch, mu(m), &short);
        for (i, (t, exact)) in
            [(Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0), lift), (Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), 1.0)]
                .into_iter()
                .enumerate()
        {
            let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &[t], &cfg).unwrap();
            let b = tq.bounds;
            assert!(
                b.lower <= exact * (1.0 + 1e-9) && exact <= b.upper * (1.0 + 1e-9),
                "μ {m}, λ = r/100, case {i}: {b:?} vs {exact}"
            );
            assert!(
                cfg.converged(b.lower, b.upper) && tq.resists() == Some(true),
                "μ {m}, λ = r/100, case {i}: {tq:?}"
            );
        }
    }
    // Off the span: torque about the fingers' line, and (for one finger) a force it
    // cannot push.
    let off =
        [(&pinch, Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)), (&finger, Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0))];
    for (i, (grasp, t)) in off.into_iter().enumerate() {
        let gws = GraspWrenchSpace::new(grasp, mu(0.5), &reference());
        let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &[t], &cfg).unwrap();
        assert_eq!(tq.resists(), Some(false), "case {i}: {tq:?}");
    }
}

/// A set thinner than `zero_support` (a simplex times `x₅ ∈ [−10⁻¹³, 10⁻¹³]`), which the
/// rank test takes as lying in the hyperplane `x₅ = 0`: a task just off it
/// (`u·t = 10⁻⁸`) is bounded by the set's support along `±u`, which proves nothing.
/// The set does reach `s = 10⁻¹³/10⁻⁸ = 10⁻⁵` of the task, so the task is resisted, if
/// barely, and must not be called unresisted. A task in the hyperplane that the set
/// cannot push along at all is then proved unresisted in the hyperplane, under its own
/// index.
#[test]
fn a_task_just_off_a_rounding_thin_set_is_bounded_not_unresisted() {
    let mut points: Vec<Wrench> = [-1e-13, 1e-13].into_iter().map(|z| Wrench::ith(5, z)).collect();
    points.extend((0..5).flat_map(|i| [-1e-13, 1e-13].map(|z| Wrench::ith(i, 1.0) + Wrench::ith(5, z))));
    let off = Wrench::new(0.2, 0.2, 0.2, 0.2, 0.2, 1e-8);
    let pull = Wrench::ith(0, -1.0);
    let cfg = QualityConfig::default();
    let set = Points(points.clone());
    let tq = task_quality(&set, points.clone(), &[off], &cfg).unwrap();
    assert!(tq.resists() != Some(false) && tq.unresisted.is_none(), "{tq:?}");
    let b = tq.per_task[0];
    // The set reaches 10⁻¹³ along x₅, so s = 10⁻⁵ of the task is in it.
    assert!(b.lower <= 1e-5 && 1e-5 * (1.0 - 1e-6) <= b.upper, "{b:?}");
    let tq = task_quality(&set, points.clone(), &[off, pull], &cfg).unwrap();
    let unresisted = tq.unresisted.as_ref().unwrap_or_else(|| panic!("{tq:?}"));
    assert_eq!(unresisted.task, 1, "{tq:?}");
    assert_eq!(tq.resists(), Some(false));
}

/// Four fingers below the equator, each friction cone tangent to the horizontal plane:
/// no finger can push down, but every one can push sideways as far as the tangent. The
/// origin is on the boundary of the GWS where it is round, so the inner hull's facets
/// by the origin are chords whose normals only approach the witness (−z with some
/// torque). Every goal, and the off-centre ball, also in balanced coordinates, must prove
/// the grasp not force closure with a witness whose support is zero; without the push off a near-witness, the sphere
/// measure ran 138 steps and stopped `Undecided` at an upper bound of 4·10⁻¹¹ N.
#[test]
fn a_grasp_tangent_to_its_limit_is_proved_not_force_closure() {
    let r = RADIUS;
    for m in [0.3f64, 0.5, 1.0] {
        let polar = std::f64::consts::FRAC_PI_2 + m.atan();
        for turn in [0.3, 0.7, 1.1] {
            let grasp = Grasp::new(
                (0..4)
                    .map(|i| {
                        let a = turn + i as f64 * std::f64::consts::FRAC_PI_2;
                        let n = [polar.sin() * a.cos(), polar.sin() * a.sin(), polar.cos()];
                        c(n.map(|x| x * r), n)
                    })
                    .collect(),
            )
            .unwrap();
            let center = Wrench::new(0.2, 0.0, 0.1, 0.0, -0.1, 0.0);
            // λ = 100 m puts the torques 2,000 times below the forces: balanced coordinates.
            for (what, goal, centre, length) in [
                ("value", Goal::Value, Wrench::zeros(), r),
                ("force closure", Goal::ForceClosure, Wrench::zeros(), r),
                ("value, off-centre ball", Goal::Value, center, r),
                ("value, balanced", Goal::Value, Wrench::zeros(), 100.0),
                ("value, off-centre ball, balanced", Goal::Value, center, 100.0),
            ] {
                let gws = GraspWrenchSpace::new(&grasp, mu(m), &TorqueReference::new([0.0; 3], length).unwrap());
                let initial = gws.initial_wrenches();
                let config = QualityConfig { goal, ..QualityConfig::default() };
                let q = ball_quality(&gws, initial.clone(), &centre, &config).unwrap().quality;
                let Quality::NotForceClosure(w) = q else { panic!("μ {m}, turn {turn}, {what}: {q:?}") };
                let (_, point) = gws.support(&w.direction);
                let exact = hull::dot2(&w.direction.into(), &point.into());
                // Zero to `zero_support`, plus the rounding allowance.
                let allowance = POINT_ROUNDING * 10.0;
                assert!(
                    exact <= w.support && w.support <= 1e-12 + allowance,
                    "μ {m}, turn {turn}, {what}: {w:?}, {exact:e}"
                );
                assert!((w.direction.norm() - 1.0).abs() < 1e-12);
            }
        }
    }
}

/// The task measure on two-finger grasps (rank 5: no torque about the fingers' line)
/// for task wrenches in their span, against an independent computation in the span's
/// own five coordinates: from below, the ray exit of the five-dimensional hull of
/// DGWS_Q2 with 16 edges per cone, projected onto an orthonormal basis of the span
/// (a polytope inside the GWS, with no thickening); from above, `h(u)/(u·t)` over
/// 20,000 random directions `u` of the span.
#[test]
fn a_two_finger_task_value_is_bracketed_by_references_in_its_span() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut checked = 0;
    for case in 0..12 {
        // Two fingers facing each other through the centre, at random.
        let d = unit(&mut rng);
        let grasp = Grasp::new(vec![c(d.map(|x| x * RADIUS), d), c(d.map(|x| -x * RADIUS), d.map(|x| -x))]).unwrap();
        let f = mu(rng.random_range(0.2..1.2));
        let gws = GraspWrenchSpace::new(&grasp, f, &reference());
        // A task wrench in the span: the wrench of random forces at the two contacts.
        let t: Wrench = gws.cones().iter().map(|cone| cone.wrench(&nalgebra::Vector3::from(unit(&mut rng)))).sum();
        let tq = task_quality(&gws, gws.edge_wrenches(4, EdgeConvention::UnitNorm), &[t], &QualityConfig::default())
            .unwrap();
        let b = tq.bounds;
        // An orthonormal basis of the span, from the Q2 points' singular vectors.
        let points = minkowski_points(&gws, 16, EdgeConvention::UnitNorm).unwrap();
        let m = nalgebra::DMatrix::from_fn(6, points.len(), |i, j| points[j][i]);
        let svd = m.clone().svd(true, false);
        let mut order: Vec<usize> = (0..6).collect();
        order.sort_by(|&x, &y| svd.singular_values[y].total_cmp(&svd.singular_values[x]));
        let u = svd.u.unwrap();
        assert!(svd.singular_values[order[5]] < 1e-9 * svd.singular_values[order[0]], "case {case}: rank 5");
        let basis: Vec<Wrench> = order[..5].iter().map(|&k| Wrench::from_fn(|i, _| u[(i, k)])).collect();
        let coords = |w: &Wrench| -> [f64; 5] { std::array::from_fn(|k| basis[k].dot(w)) };
        let projected: Vec<[f64; 5]> = points.iter().map(coords).collect();
        let h5 = hull::ConvexHull::<5>::new(&projected, hull::HullConfig::default()).unwrap();
        let t5 = coords(&t);
        let below = h5
            .facets()
            .filter_map(|fa| {
                let nt: f64 = (0..5).map(|k| fa.normal[k] * t5[k]).sum();
                (nt > 0.0).then(|| fa.offset.max(0.0) / nt)
            })
            .fold(f64::INFINITY, f64::min);
        let bound = |y: &[f64; 5]| {
            let dir = (0..5).fold(Wrench::zeros(), |s, k| s + basis[k] * y[k]);
            if dir.dot(&t) > 0.0 { gws.support(&dir).0 / dir.dot(&t) } else { f64::INFINITY }
        };
        let (mut above, mut best) = (f64::INFINITY, [0.0; 5]);
        for _ in 0..20000 {
            let y: [f64; 5] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            if bound(&y) < above {
                (above, best) = (bound(&y), y);
            }
        }
        // Then a random local search from the best, in shrinking steps.
        for step in [0.1, 0.03, 0.01, 0.003, 0.001, 0.0003] {
            for _ in 0..1000 {
                let y: [f64; 5] = std::array::from_fn(|k| best[k] + step * rng.random_range(-1.0..1.0));
                if bound(&y) < above {
                    (above, best) = (bound(&y), y);
                }
            }
        }
        assert!(tq.resists() == Some(true), "case {case}: {tq:?}");
        assert!(
            below <= b.upper * (1.0 + 1e-9) && b.lower <= above * (1.0 + 1e-9),
            "case {case}: {b:?}, {below} / {above}"
        );
        // The search is close above; Q2 is below by its linearisation (its cones have no
        // spherical cap: up to a third along the axis of a wide cone), but not zero.
        assert!(below > 0.5 * b.lower && above <= 1.01 * b.upper, "case {case}: {b:?}, {below} / {above}");
        checked += 1;
    }
    assert_eq!(checked, 12);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

    /// The two measures agree on what a grasp cannot do: the direction that proves a
    /// grasp not force closure is a task wrench it is proved not to resist, and a grasp
    /// proved force closure resists every task wrench.
    #[test]
    fn the_sphere_witness_is_an_unresisted_task(seed in any::<u64>(), k in 1usize..5, mu_v in 0.1f64..1.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let gws = GraspWrenchSpace::new(&grasp, mu(mu_v), &reference());
        let initial = gws.initial_wrenches();
        let sphere = sphere_quality(&gws, initial.clone(), &QualityConfig::default()).unwrap().quality;
        let tasks: Vec<Wrench> = match sphere {
            Quality::NotForceClosure(w) => vec![w.direction],
            _ => (0..3).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect(),
        };
        let t = task_quality(&gws, initial, &tasks, &QualityConfig::default()).unwrap();
        match sphere {
            Quality::NotForceClosure(_) => prop_assert_eq!(t.resists(), Some(false), "{:?} {:?}", sphere, t),
            Quality::ForceClosure(_) => prop_assert_eq!(t.resists(), Some(true), "{:?} {:?}", sphere, t),
            Quality::Undecided(_) => {}
        }
    }
}

// Soft fingers (`Friction::soft`): a moment about the normal of at most γ·f_n.

/// Two antipodal contacts 2d apart along z, as a parallel-jaw gripper's pads.
fn pinch(d: f64) -> Grasp {
    Grasp::new(vec![c([0.0, 0.0, d], [0.0, 0.0, 1.0]), c([0.0, 0.0, -d], [0.0, 0.0, -1.0])]).unwrap()
}

/// Two point contacts on a line cannot stop the object spinning about it; two soft
/// fingers can, by their torsional friction, and the weakest direction's support is at
/// most the pure twist's, 2γ/λ. The bounds bracket the independent references: a dense
/// DGWS_Q2 of the soft edges (each with either moment) from below, sampled exact
/// supports from above.
#[test]
fn two_soft_fingers_hold_what_two_point_contacts_cannot() {
    let grasp = pinch(0.03);
    let point = exact(&grasp, mu(0.5), reference());
    let Quality::NotForceClosure(w) = point.quality else { panic!("{point:?}") };
    // The witness is the spin about the line between the contacts.
    assert!(w.direction[5].abs() > 1.0 - 1e-9, "{w:?}");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for gamma in [0.001, 0.005, 0.02] {
        let soft = Friction::soft(0.5, gamma).unwrap();
        let report = exact(&grasp, soft, reference());
        let Quality::ForceClosure(b) = report.quality else { panic!("γ {gamma}: {report:?}") };
        assert!(b.upper - b.lower <= 1e-3 * b.upper + 1e-12, "γ {gamma}: {b:?}");
        assert!(b.upper <= 2.0 * gamma / RADIUS * (1.0 + 1e-9), "γ {gamma}: {b:?}");
        let gws = GraspWrenchSpace::new(&grasp, soft, &reference());
        let points = minkowski_points(&gws, 24, EdgeConvention::UnitNorm).unwrap();
        assert_eq!(points.len(), 49 * 49);
        let below = full_hull_quality(&points, &QualityConfig::default()).unwrap().quality.bounds().lower;
        assert!(below > 0.0 && below <= b.upper * (1.0 + 1e-9), "γ {gamma}: dense Q2 {below} against {b:?}");
        let above = sampled_upper(&gws, &mut rng, 20000);
        assert!(b.lower <= above * (1.0 + 1e-9), "γ {gamma}: lower {} above sampled {above}", b.lower);
        // The sampling closes in on the value from above; the dense polytope from below to
        // within the spherical cap it misses (up to 1 − cos(atan μ) = 10.6 %, as for point
        // contacts, `docs/benchmarks.md`).
        assert!(below >= 0.88 * b.lower && above <= 1.01 * b.upper, "γ {gamma}: {below} {b:?} {above}");
    }
}

/// Closed forms for the pinch of two soft fingers 60 mm apart along z. Nothing but the
/// pads' torsion can twist the object about z (the contact forces act on that axis), so
/// the pinch resists a task torque of 1 N·m about z up to the scale `2γ` exactly, and not
/// at all with point contacts. For small γ the sphere's Q is just below the twist's
/// support 2γ/λ: the other directions' supports are near 1 N (a push across the axis can
/// use `2 sin(atan μ) = 0.89` N).
#[test]
fn a_soft_pinch_twists_by_its_torsion_alone() {
    let grasp = pinch(0.03);
    let twist = [Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0 / RADIUS)];
    let config = QualityConfig::default();
    let point = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
    let q = task_quality_of(&point, Method::Exact, &twist, &config).unwrap();
    assert!(q.unresisted.is_some() && q.bounds.upper <= 1e-9, "{q:?}");
    for gamma in [0.0005, 0.001, 0.005] {
        let gws = GraspWrenchSpace::new(&grasp, Friction::soft(0.5, gamma).unwrap(), &reference());
        let t = task_quality_of(&gws, Method::Exact, &twist, &config).unwrap().bounds;
        assert!(t.lower <= 2.0 * gamma * (1.0 + 1e-9) && t.upper >= 2.0 * gamma * (1.0 - 1e-9), "γ {gamma}: {t:?}");
        assert!(t.upper - t.lower <= 1e-3 * t.upper, "γ {gamma}: {t:?}");
        let b = exact(&grasp, Friction::soft(0.5, gamma).unwrap(), reference()).quality.bounds();
        let q = 2.0 * gamma / RADIUS;
        // The twist's support bounds Q; directions a little off it, mixing in a push or a
        // turn, reach slightly less (5·10⁻⁵ relative at γ = 0.5 mm), not much less.
        assert!(b.upper <= q * (1.0 + 1e-9) && b.lower >= 0.99 * q, "γ {gamma}: {b:?} against {q}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(24), ..ProptestConfig::default() })]

    /// More torsional friction never lowers the exact Q (the soft CWS are nested, the
    /// point contact, γ = 0, innermost), and never turns a force-closure grasp into one
    /// that is not.
    #[test]
    fn more_torsion_never_lowers(seed in any::<u64>(), k in 2usize..5, g1 in 0.0f64..0.02, dg in 0.0f64..0.02) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let qualities = [0.0, g1, g1 + dg].map(|g| exact(&grasp, Friction::soft(0.5, g).unwrap(), reference()).quality);
        for pair in qualities.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            prop_assert!(a.bounds().lower <= b.bounds().upper * (1.0 + 1e-9) + 1e-12, "{:?} -> {:?}", a, b);
            prop_assert!(!(a.is_force_closure() && matches!(b, Quality::NotForceClosure(_))), "{:?} -> {:?}", a, b);
        }
    }

    /// The certified bounds with soft fingers bracket the dense soft DGWS_Q2 (each edge
    /// with either moment) from below and the sampled supports from above, as for point
    /// contacts (`support_point_is_in_the_gws` checks the soft support points).
    #[test]
    fn soft_bounds_bracket_independent_references(seed in any::<u64>(), gamma in 0.0005f64..0.02, mu_v in 0.2f64..1.5) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, 3);
        let f = Friction::soft(mu_v, gamma).unwrap();
        let gws = GraspWrenchSpace::new(&grasp, f, &reference());
        let report = exact(&grasp, f, reference());
        prop_assume!(report.quality.is_force_closure());
        bracket(&gws, report.quality.bounds(), 8, 5000, &mut rng)?;
    }
}

/// The linearised baselines take a soft finger's moments too: Q1(m) ≤ Q2(m) ≤ exact Q
/// with unit-norm edges, each edge with either moment; the pinch is force closure in
/// all three.
#[test]
fn soft_baselines_stay_below_the_exact_measure() {
    let soft = Friction::soft(0.5, 0.005).unwrap();
    let grasp = pinch(0.03);
    let conv = EdgeConvention::UnitNorm;
    let q1 = value(Method::L1 { edges: 8, convention: conv }, &grasp, soft);
    let q2 = value(Method::Linf { edges: 8, convention: conv }, &grasp, soft);
    let q = exact(&grasp, soft, reference()).quality.bounds();
    assert!(0.0 < q1 && q1 <= q2 * (1.0 + 1e-9) && q2 <= q.upper * (1.0 + 1e-9), "{q1} {q2} {q:?}");
}

/// Torsional friction that is negative, NaN or infinite is a typed error naming it, and
/// one out of scale with λ (γ/λ above 10⁶) is refused by the measures, naming the
/// contact and the ratio.
#[test]
fn bad_torsion_is_a_typed_error() {
    for bad in [-1e-3, f64::NAN, f64::INFINITY] {
        let e = Friction::soft(0.5, bad).unwrap_err();
        assert!(matches!(e, grasp::Error::Torsion { .. }), "{bad}: {e:?}");
        assert!(e.to_string().contains(&format!("{bad}")), "{e}");
    }
    assert!(matches!(Friction::soft(0.0, 0.01), Err(grasp::Error::Friction { .. })));
    let huge = Friction::soft(0.5, RADIUS * 2e6).unwrap();
    let e = SphereEvaluator::new(huge, reference(), Method::Exact).unwrap().try_quality(&pinch(0.03)).unwrap_err();
    let Error::TorsionRatio { contact: 0, ratio } = e else { panic!("{e:?}") };
    assert!((ratio - 2e6).abs() < 1e-3, "{ratio}");
    assert!(e.to_string().contains("torsional friction"), "{e}");
    let fine = Friction::soft(0.5, RADIUS * 0.9e6).unwrap();
    assert!(SphereEvaluator::new(fine, reference(), Method::Exact).unwrap().try_quality(&pinch(0.03)).is_ok());
    // γ/λ exactly 10⁶ is within the limit; the next number up is not.
    let unit = TorqueReference::new([0.0; 3], 1.0).unwrap();
    let at = |gamma: f64| GraspWrenchSpace::checked(&pinch(0.03), Friction::soft(0.5, gamma).unwrap(), &unit);
    assert!(at(1e6).is_ok());
    assert!(matches!(at(1e6f64.next_up()), Err(Error::TorsionRatio { contact: 0, .. })));
}

/// The certified lower bound on a polytope (14 random points in 6-D about the origin, at
/// scales 10⁻⁶, 1 and 10⁶), converged to rel. 1e-9, against its inradius found without
/// the hull: every 6-subset whose hyperplane (normal: the eigenvector of the smallest
/// eigenvalue of `RᵀR`, `R` the subset's edge vectors) has all other points
/// on the origin's side is a facet, and each facet contributes `min_v n·v / ‖n‖` over
/// its vertices in twice the working precision, which is at most the exact distance of
/// its hyperplane. Facet offsets round either way by about 10⁻¹⁶ of the scale, so
/// without the certification slack the lower bound exceeds the inradius.
#[test]
fn a_polytope_lower_bound_stays_below_its_inradius() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let config = QualityConfig { rel_tol: 1e-9, ..QualityConfig::default() };
    let mut checked = 0;
    while checked < 24 {
        let scale = [1e-6, 1.0, 1e6][checked % 3];
        let points: Vec<Wrench> = (0..14)
            .map(|_| {
                let v = Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0));
                v.normalize() * (rng.random_range(0.5..1.0) * scale)
            })
            .collect();
        let mut inradius = f64::INFINITY;
        let mut around = true;
        for mask in 0u32..1 << 14 {
            if mask.count_ones() != 6 {
                continue;
            }
            let chosen: Vec<&Wrench> = (0..14).filter(|i| mask >> i & 1 == 1).map(|i| &points[i]).collect();
            let rows = nalgebra::SMatrix::<f64, 5, 6>::from_fn(|r, c| chosen[r + 1][c] - chosen[0][c]);
            let eigen = (rows.transpose() * rows).symmetric_eigen();
            let k = eigen.eigenvalues.imin();
            let mut n = Wrench::from_fn(|i, _| eigen.eigenvectors[(i, k)]);
            // A facet has every other point on one side; its outward normal faces away
            // from them.
            let off = |n: &Wrench| {
                let b = n.dot(chosen[0]);
                (b, points.iter().map(|p| n.dot(p) - b).fold(f64::NEG_INFINITY, f64::max))
            };
            let (mut b, side) = off(&n);
            if side > 1e-9 * scale {
                n = -n;
                let (flipped, side) = off(&n);
                if side > 1e-9 * scale {
                    continue;
                }
                b = flipped;
            }
            around &= b > 1e-9 * scale;
            let length = hull::dot2(&n.into(), &n.into()).sqrt();
            let exact =
                chosen.iter().map(|v| hull::dot2(&n.into(), &(**v).into())).fold(f64::INFINITY, f64::min) / length;
            inradius = inradius.min(exact);
        }
        if !around {
            continue;
        }
        let q = sphere_quality(&Points(points.clone()), points.clone(), &config).unwrap().quality;
        let Quality::ForceClosure(b) = q else { panic!("scale {scale:e}: {q:?}") };
        assert!(b.lower <= inradius && inradius <= b.upper, "scale {scale:e}: {b:?} against {inradius:e}");
        checked += 1;
    }
}

/// `in_units_of(s)` divides every value in N by `s` (the absolute tolerance, the zero
/// support, a threshold and a bin width) and leaves the dimensionless ones as they were.
#[test]
fn in_units_of_divides_every_value_in_newtons() {
    let s = 1e3;
    let histogram = Goal::Histogram { bin_width: 0.01, threshold: 0.02 };
    for (goal, scaled) in [
        (histogram, Goal::Histogram { bin_width: 0.01 / s, threshold: 0.02 / s }),
        (Goal::Threshold(0.5), Goal::Threshold(0.5 / s)),
        (Goal::Value, Goal::Value),
        (Goal::ForceClosure, Goal::ForceClosure),
    ] {
        let base =
            QualityConfig { abs_tol: 3e-9, zero_support: 2e-12, goal, rel_tol: 1e-4, ..QualityConfig::default() };
        let expected = QualityConfig { abs_tol: 3e-9 / s, zero_support: 2e-12 / s, goal: scaled, ..base };
        assert_eq!(base.in_units_of(s), expected, "{goal:?}");
    }
}

/// The task measure on unit-normal edges (‖f‖ = √(1 + μ²), as GraspIt! and Dex-Net use)
/// is the unit-norm measure of the same edges scaled by √(1 + μ²): every bound, every
/// task's bounds and an unresisted task's witness support, rounded outward.
#[test]
fn unit_normal_task_baselines_are_the_unit_norm_ones_scaled() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let config = QualityConfig::default();
    let mut unresisted = 0;
    for case in 0..24 {
        let m = [0.3, 0.7, 1.4][case % 3];
        let grasp = sphere_grasp(&mut rng, 2 + case % 4);
        let gws = GraspWrenchSpace::new(&grasp, mu(m), &reference());
        let tasks: Vec<Wrench> = (0..3).map(|_| Wrench::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
        let s = 1f64.hypot(m);
        for linf in [false, true] {
            let method = |convention| {
                if linf { Method::Linf { edges: 6, convention } } else { Method::L1 { edges: 6, convention } }
            };
            let a = task_quality_of(&gws, method(EdgeConvention::UnitNorm), &tasks, &config).unwrap();
            let b = task_quality_of(&gws, method(EdgeConvention::UnitNormal), &tasks, &config).unwrap();
            let what = format!("case {case}, μ {m}, L∞ {linf}: {a:?} {b:?}");
            let close = |x: f64, y: f64| x == y || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-12;
            assert!(close(b.bounds.lower, s * a.bounds.lower) && close(b.bounds.upper, s * a.bounds.upper), "{what}");
            for (p, q) in a.per_task.iter().zip(&b.per_task) {
                assert!(close(q.lower, s * p.lower) && close(q.upper, s * p.upper), "{what}");
            }
            assert_eq!(a.unresisted.is_some(), b.unresisted.is_some(), "{what}");
            if let (Some(p), Some(q)) = (&a.unresisted, &b.unresisted) {
                // The supports are near zero: compared relatively, with no absolute slack.
                let (x, y) = (q.witness.support, s * p.witness.support);
                assert!(p.task == q.task && (x - y).abs() <= 1e-9 * x.abs().max(y.abs()), "{what}");
                unresisted += 1;
            }
        }
    }
    assert!(unresisted > 0, "no task was unresisted, so the witnesses were not compared");
}

/// The origin only just inside: a cross-polytope shifted so that the origin lies `d`
/// inside one facet, with `d` just above `zero_support`, so the support along that
/// facet's normal proves nothing either way but the facet's certified distance is not
/// above `zero_support` for every `d`. Whatever the verdict, a force-closure one must
/// rest on a lower bound above `zero_support`.
#[test]
fn a_force_closure_verdict_rests_on_a_lower_bound_above_zero_support() {
    let config = QualityConfig::default();
    let n = Wrench::repeat(1.0 / 6f64.sqrt());
    let mut verdicts = [0; 3];
    for k in 0..40 {
        let d = config.zero_support * (1.0 + 0.005 * k as f64);
        let shift = n * (1.0 / 6f64.sqrt() - d);
        let points: Vec<Wrench> = (0..12)
            .map(|i| {
                let mut e = Wrench::zeros();
                e[i % 6] = if i < 6 { 1.0 } else { -1.0 };
                e - shift
            })
            .collect();
        let q = sphere_quality(&Points(points.clone()), points, &config).unwrap().quality;
        match q {
            Quality::ForceClosure(b) => {
                assert!(b.lower > config.zero_support, "d {d:e}: {b:?}");
                verdicts[0] += 1;
            }
            Quality::Undecided(_) => verdicts[1] += 1,
            Quality::NotForceClosure(_) => verdicts[2] += 1,
        }
    }
    assert!(verdicts[1] > 0, "no grasp in the window where the bounds cannot decide: {verdicts:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The linearised sets' support functions against their point sets: the L1 set's is
    /// the largest of `u·w` over the union of edge wrenches and the zero wrench, the L∞
    /// set's the largest over the Minkowski sum's points (`(m + 1)^k` of them), each with
    /// a point that attains it; both are at most the exact GWS's; and a mapped set's is
    /// the inner set's along `Lᵀu`, at the mapped point.
    #[test]
    fn support_functions_agree_with_their_point_sets(
        seed in 0u64..1000,
        k in 2usize..4,
        m in 3usize..6,
        u in proptest::array::uniform6(-1.0..1.0f64),
        map in proptest::array::uniform6(0.2..2.0f64),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = sphere_grasp(&mut rng, k);
        let gws = GraspWrenchSpace::new(&grasp, mu(0.5), &reference());
        let u = Wrench::from(u);
        prop_assume!(u.norm() > 1e-3);
        let brute = |points: &[Wrench]| points.iter().map(|w| u.dot(w)).fold(0.0, f64::max);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + a.abs());
        for convention in [EdgeConvention::UnitNorm, EdgeConvention::UnitNormal] {
            let (l1, linf) = (UnionGws::new(&gws, m, convention).unwrap(), LinearizedGws::new(&gws, m, convention).unwrap());
            let (h1, w1) = l1.support(&u);
            prop_assert!(close(h1, brute(&union_points(&gws, m, convention).unwrap())), "L1 {}", h1);
            prop_assert!(close(u.dot(&w1), h1));
            let (h2, w2) = linf.support(&u);
            let sums = minkowski_points(&gws, m, convention).unwrap();
            prop_assert_eq!(sums.len(), (m + 1).pow(k as u32));
            prop_assert!(close(h2, brute(&sums)), "L∞ {}", h2);
            prop_assert!(close(u.dot(&w2), h2));
            if convention == EdgeConvention::UnitNorm {
                let (h, _) = gws.support(&u);
                prop_assert!(h1 <= h + 1e-12 && h2 <= h + 1e-12, "{} {} above the exact {}", h1, h2, h);
            }
        }
        let l = nalgebra::Matrix6::from_diagonal(&Wrench::from(map));
        let (h, w) = Mapped::new(&gws, l).support(&u);
        let (inner, w_inner) = gws.support(&(l.transpose() * u));
        prop_assert!(close(h, inner) && (w - l * w_inner).norm() <= 1e-12);
    }
}

/// A mapped set's witness goes back to the inner set's: along `Lᵀu / ‖Lᵀu‖` with the
/// support divided by `‖Lᵀu‖`; a map that is not finite leaves the witness as it is.
#[test]
fn a_witness_maps_back_through_a_finite_map_only() {
    let gws = GraspWrenchSpace::new(&sphere_grasp(&mut ChaCha8Rng::seed_from_u64(3), 3), mu(0.5), &reference());
    let witness = Witness { direction: Wrench::new(0.6, 0.8, 0.0, 0.0, 0.0, 0.0), support: 0.5 };
    let map = nalgebra::Matrix6::from_diagonal(&Wrench::new(2.0, 0.5, 1.0, 1.0, 1.0, 1.0));
    let back = Mapped::new(&gws, map).unmap_witness(&witness);
    let along = Wrench::new(1.2, 0.4, 0.0, 0.0, 0.0, 0.0);
    assert!((back.direction - along / along.norm()).norm() < 1e-15, "{back:?}");
    assert!((back.support - 0.5 / along.norm()).abs() < 1e-15, "{back:?}");
    let broken = nalgebra::Matrix6::from_diagonal(&Wrench::new(f64::INFINITY, 1.0, 1.0, 1.0, 1.0, 1.0));
    assert_eq!(Mapped::new(&gws, broken).unmap_witness(&witness), witness);
    assert_eq!(Mapped::new(&gws, nalgebra::Matrix6::zeros()).unmap_witness(&witness), witness);
}

/// The Minkowski point set's limit counts the zero wrench of every finger: 3 contacts
/// with 125 edges each make 126³ = 2,000,376 sums, over [`MAX_MINKOWSKI_POINTS`].
#[test]
fn the_minkowski_limit_counts_every_sum() {
    let gws = GraspWrenchSpace::new(&sphere_grasp(&mut ChaCha8Rng::seed_from_u64(5), 3), mu(0.5), &reference());
    let e = minkowski_points(&gws, 125, EdgeConvention::UnitNorm).unwrap_err();
    assert!(matches!(e, Error::TooManyPoints { edges: 125, contacts: 3, limit: MAX_MINKOWSKI_POINTS }), "{e:?}");
}
