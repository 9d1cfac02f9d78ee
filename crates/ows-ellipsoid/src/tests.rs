use super::*;
use grasp::{Contact, Friction, Grasp, Quality};
use nalgebra::{Rotation3, Vector3};
use object::{SurfaceSampler, primitives};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wrench::QualityConfig;

fn mu() -> Friction {
    Friction::new(0.5).unwrap()
}

fn config() -> MveeConfig {
    MveeConfig { tolerance: 1e-6, max_iterations: 100_000, rank_tolerance: 1e-6, floor_semi_axis: 1e-3 }
}

#[test]
fn mvee_of_known_sets() {
    // Cube corners: the minimum ellipsoid is the circumscribed sphere, radius √3.
    let corners: Vec<Vector3<f64>> = (0..8)
        .map(|i| {
            Vector3::new(
                if i & 1 == 1 { 1.0 } else { -1.0 },
                if i & 2 == 2 { 1.0 } else { -1.0 },
                if i & 4 == 4 { 1.0 } else { -1.0 },
            )
        })
        .collect();
    let e = mvee(&corners, &config()).unwrap();
    assert_eq!(e.rank, 3);
    for (a, _) in e.axes() {
        assert!((a - 3f64.sqrt()).abs() < 1e-5, "{a}");
    }
    assert!(e.center.norm() < 1e-9);
    // Points on an ellipsoid with semi-axes 3, 2, 1, rotated and shifted: recovered.
    let rot = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
    let shift = Vector3::new(0.5, -1.0, 2.0);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<Vector3<f64>> = (0..400)
        .map(|_| {
            let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            rot * Vector3::new(3.0 * d.x, 2.0 * d.y, d.z) + shift
        })
        .collect();
    let e = mvee(&pts, &config()).unwrap();
    let axes = e.axes();
    for (got, want) in axes.iter().zip([3.0, 2.0, 1.0]) {
        assert!((got.0 - want).abs() < 2e-3 * want, "{} vs {want}", got.0);
    }
    assert!((e.center - shift).norm() < 1e-3);
    // A planar set: rank 2 and the floor semi-axis out of the plane.
    let flat: Vec<Vector3<f64>> = pts.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect();
    let e = mvee(&flat, &config()).unwrap();
    assert_eq!(e.rank, 2);
    assert!((e.axes()[2].0 - 1e-3).abs() < 1e-9);
    // One point, repeated: rank 0, a floor sphere.
    let e = mvee(&[Vector3::new(1.0, 2.0, 3.0); 5], &config()).unwrap();
    assert_eq!(e.rank, 0);
    assert!(e.level(&Vector3::new(1.0, 2.0, 3.0)) < 1e-12);
    // Bad input.
    assert!(matches!(mvee(&[], &config()), Err(Error::NoSamples)));
    assert!(matches!(mvee(&[Vector3::new(f64::NAN, 0.0, 0.0)], &config()), Err(Error::NonFiniteSample { .. })));
    for tolerance in [0.0, -1e-5, f64::NAN, f64::INFINITY] {
        let bad = MveeConfig { tolerance, ..config() };
        assert!(matches!(mvee(&pts, &bad), Err(Error::MveeSetting { what: "tolerance", .. })), "{tolerance}");
    }
    for rank_tolerance in [-1e-6, 1.0, f64::NAN] {
        let bad = MveeConfig { rank_tolerance, ..config() };
        assert!(matches!(mvee(&pts, &bad), Err(Error::MveeSetting { what: "rank tolerance", .. })), "{rank_tolerance}");
    }
    // Too few iterations for the tolerance: a typed error with the distance still to go,
    // not an ellipsoid short of the minimum. A simplex needs none (uniform weights are
    // its optimum).
    match mvee(&pts, &MveeConfig { max_iterations: 3, ..config() }) {
        Err(Error::EllipsoidNotConverged { iterations: 3, beyond }) => assert!(beyond > 1e-6, "{beyond}"),
        other => panic!("{other:?}"),
    }
    let tetrahedron = [corners[0], corners[3], corners[5], corners[6]];
    assert!(mvee(&tetrahedron, &MveeConfig { max_iterations: 0, ..config() }).is_ok());
    for floor_semi_axis in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let bad = MveeConfig { floor_semi_axis, ..config() };
        assert!(matches!(mvee(&pts, &bad), Err(Error::FloorSemiAxis { .. })), "{floor_semi_axis}");
    }
}

/// Whether a direction is spanned depends on its spread relative to the largest, not on
/// the set's size: a box 10⁻³ as thick as it is wide spans three directions and one
/// 10⁻⁸ as thick spans two (against the rank tolerance 10⁻⁶), at widths from 1 mm to
/// 1 km.
#[test]
fn mvee_rank_does_not_depend_on_scale() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let unit: Vec<Vector3<f64>> = (0..200).map(|_| Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))).collect();
    let rot = Rotation3::from_euler_angles(0.4, 1.0, -2.0);
    for scale in [1e-3, 1.0, 1e3] {
        for (thickness, rank) in [(1e-3, 3), (1e-8, 2)] {
            let points: Vec<Vector3<f64>> =
                unit.iter().map(|p| rot * Vector3::new(p.x, p.y, thickness * p.z) * scale).collect();
            let e = mvee(&points, &config()).unwrap();
            assert_eq!(e.rank, rank, "scale {scale}, thickness {thickness}");
        }
    }
}

/// Bounds on `−log det A` of the minimum ellipsoid `{x : (x − c)ᵀ A (x − c) ≤ 1}` in
/// `R^K` enclosing `points`, from Titterington's multiplicative algorithm (1976) on the
/// dual, which is not Khachiyan's.
///
/// - Below: for any weights `u` in the simplex, with `Π(u) = Σ uᵢ pᵢ pᵢᵀ − p̄ p̄ᵀ` and
///   `p̄ = Σ uᵢ pᵢ`, an enclosing ellipsoid has `tr(A Π) ≤ Σ uᵢ (pᵢ − c)ᵀ A (pᵢ − c) ≤ 1`,
///   so `det(A Π) ≤ K^{−K}` by the arithmetic–geometric mean inequality:
///   `−log det A ≥ log det(K Π(u))`, whatever `u` the iteration ends with.
/// - Above: the ellipsoid `A = (K Π(u))⁻¹` shrunk to enclose every point exactly.
fn dual_log_volume_bounds<const K: usize, const K1: usize>(points: &[nalgebra::SVector<f64, K>]) -> (f64, f64) {
    use nalgebra::{SMatrix, SVector};
    let n = points.len();
    let lifted: Vec<SVector<f64, K1>> =
        points.iter().map(|p| SVector::from_fn(|i, _| if i < K { p[i] } else { 1.0 })).collect();
    let mut u = vec![1.0 / n as f64; n];
    for _ in 0..100_000 {
        let x = lifted.iter().zip(&u).fold(SMatrix::<f64, K1, K1>::zeros(), |x, (q, &w)| x + w * q * q.transpose());
        let Some(inv) = x.try_inverse() else { break };
        let m: Vec<f64> = lifted.iter().map(|q| q.dot(&(inv * q))).collect();
        if m.iter().all(|&m| m <= K1 as f64 * (1.0 + 1e-10)) {
            break;
        }
        for (w, m) in u.iter_mut().zip(&m) {
            *w *= m / K1 as f64;
        }
    }
    let mean = points.iter().zip(&u).fold(SVector::<f64, K>::zeros(), |s, (p, &w)| s + w * p);
    let pi = points.iter().zip(&u).fold(SMatrix::<f64, K, K>::zeros(), |s, (p, &w)| s + w * p * p.transpose())
        - mean * mean.transpose();
    let kpi = nalgebra::DMatrix::from_iterator(K, K, pi.iter().map(|x| x * K as f64));
    let below = kpi.determinant().ln();
    let a = kpi.try_inverse().expect("the points span R^K");
    let worst = points
        .iter()
        .map(|p| {
            let d = nalgebra::DVector::from_iterator(K, (p - mean).iter().copied());
            d.dot(&(&a * &d))
        })
        .fold(0.0, f64::max);
    (below, below + K as f64 * worst.ln())
}

/// The ellipsoid is the minimum one to its tolerance: its `−log det A` (minus twice the
/// log volume, up to a constant) is no less than the dual bound of an independent
/// algorithm, as for any enclosing ellipsoid, and exceeds that algorithm's own enclosing
/// ellipsoid by at most `(k + 1)·tolerance`. Full sets (through the hull's vertices when
/// they are many), flat sets, sets on a line, small sets (a simplex: its vertices alone),
/// and sets far from the origin; in the flat cases the floor semi-axis's directions are
/// taken out.
#[test]
fn mvee_volume_meets_an_independent_dual_bound() {
    // With the away steps every set here converges within 27,053 iterations (a flat set
    // of 300 points with 43 hull vertices; the others within 1,670), where plain Khachiyan
    // left 6 points 1.6·10⁻⁶ short after 10⁶. The cap keeps a margin of about 2.
    let cfg = MveeConfig { tolerance: 1e-7, max_iterations: 60_000, rank_tolerance: 1e-6, floor_semi_axis: 1e-3 };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut checked = [0usize; 4];
    let mut worst_gap = 0.0f64;
    for case in 0..60 {
        let k = [3, 2, 1][case % 3];
        let n = [k + 1, k + 3, 12, 40, 300][case / 3 % 5];
        let shift = if case >= 30 { 1e3 } else { 1.0 };
        let stretch = Vector3::new(rng.random_range(0.1..3.0), rng.random_range(0.1..3.0), rng.random_range(0.1..3.0));
        let rot = Rotation3::from_euler_angles(
            rng.random_range(-3.0..3.0),
            rng.random_range(-1.5..1.5),
            rng.random_range(-3.0..3.0),
        );
        let offset = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)) * shift;
        // Coordinates in R^k, uniform in a box with every other point pushed onto the unit
        // sphere, stretched, then embedded by `rot`.
        let local: Vec<Vector3<f64>> = (0..n)
            .map(|i| {
                let g = Vector3::from_fn(|r, _| if r < k { rng.random_range(-1.0..1.0) } else { 0.0 });
                let g = if i % 2 == 0 && g.norm() > 0.0 { g.normalize() } else { g };
                g.component_mul(&stretch)
            })
            .collect();
        let points: Vec<Vector3<f64>> = local.iter().map(|p| rot * p + offset).collect();
        let e = mvee(&points, &cfg).unwrap();
        assert_eq!(e.rank, k, "case {case}");
        // Every point inside, and some on the boundary (the scaling to enclose them all).
        let top = points.iter().map(|p| e.level(p)).fold(f64::NEG_INFINITY, f64::max);
        assert!((1.0 - 1e-9..=1.0 + 1e-9).contains(&top), "case {case}: largest level {top}");
        // log det A in the span: the quadratic form on the points' own plane or line (the
        // determinant of the whole shape would lose the short axes' digits to the floor's).
        let basis = rot.matrix().columns(0, k).into_owned();
        let log_det = (basis.transpose() * e.shape * &basis).determinant().ln();
        let (below, above) = match k {
            1 => dual_log_volume_bounds::<1, 2>(
                &local.iter().map(|p| p.fixed_rows::<1>(0).into_owned()).collect::<Vec<_>>(),
            ),
            2 => dual_log_volume_bounds::<2, 3>(
                &local.iter().map(|p| p.fixed_rows::<2>(0).into_owned()).collect::<Vec<_>>(),
            ),
            _ => dual_log_volume_bounds::<3, 4>(&local),
        };
        // No enclosing ellipsoid is below the dual bound; Khachiyan's at tolerance ε is
        // within (k + 1)·ε of the minimum (`MveeConfig::tolerance`), which is at most
        // `above`.
        let slack = (k + 1) as f64 * cfg.tolerance + 1e-9;
        assert!(-log_det >= below - 1e-9, "case {case}: −log det A {} below the dual bound {below}", -log_det);
        assert!(-log_det <= above + slack, "case {case}: −log det A {} above the minimum's bound {above}", -log_det);
        worst_gap = worst_gap.max(above - below);
        checked[k] += 1;
    }
    assert_eq!(checked, [0, 20, 20, 20]);
    // The reference's own bounds met, so the checks above are sharp.
    assert!(worst_gap < 1e-8, "the reference's bounds are {worst_gap:e} apart");
}

/// `k` contacts drawn uniformly on the mesh, outward normals.
fn random_grasp(mesh: &object::Mesh, k: usize, rng: &mut ChaCha8Rng) -> Grasp {
    let s = SurfaceSampler::new(mesh).unwrap();
    Grasp::new(
        s.samples(mesh, k, rng)
            .iter()
            .map(|p| Contact::new([p.point.x, p.point.y, p.point.z], [p.normal.x, p.normal.y, p.normal.z]).unwrap())
            .collect(),
    )
    .unwrap()
}

fn ows_of(name: &str, samples: usize, reference: Option<[f64; 3]>, seed: u64) -> (object::Mesh, ObjectWrenchSpace) {
    let mesh = primitives::all().into_iter().find(|p| p.name == name).unwrap().mesh;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cfg = OwsConfig { samples, reference, torque_length: Some(0.1) };
    let ows = ObjectWrenchSpace::sample(&mesh, &cfg, &mut rng).unwrap();
    (mesh, ows)
}

fn bounds(q: Quality) -> Option<grasp::Bounds> {
    match q {
        Quality::ForceClosure(b) => Some(b),
        _ => None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

    /// The ellipsoid encloses every OWS sample, with and without gravity.
    #[test]
    fn ellipsoid_encloses_every_sample(seed in any::<u64>(), which in 0usize..9, gravity in any::<bool>()) {
        let name = primitives::all()[which].name;
        let (mesh, mut ows) = ows_of(name, 400, None, seed);
        if gravity {
            let mws = MassWrenchSpace::of_solid(&mesh, 500.0, 1.0).unwrap();
            ows = ows.with_mass(&mws, 64);
        }
        let e = OwsEllipsoid::new(&ows, None).unwrap();
        for w in ows.wrenches() {
            prop_assert!(e.level(w) <= 1.0 + 1e-9, "{name}: level {}", e.level(w));
        }
        // The force radius is the largest sample force: 1 N without gravity, c·m·g with
        // it where that is larger.
        let c = ows.wrenches().iter().map(|w| w.fixed_rows::<3>(0).norm()).fold(0.0, f64::max);
        prop_assert!((e.force_radius() - c).abs() <= 1e-12 * c, "{name}: {} against {c}", e.force_radius());
        // The map sends the ellipsoid's boundary to the unit sphere.
        let l = e.map();
        for w in ows.wrenches().iter().take(50) {
            let m = (l * (w - e.center())).norm_squared();
            prop_assert!((m - e.level(w)).abs() < 1e-9 * (1.0 + m));
        }
    }

    /// Moving r leaves the exact sampled-OWS Q_BF unchanged: a change of r is the same
    /// invertible linear map on the OWS and on the GWS.
    #[test]
    fn exact_sampled_q_is_independent_of_r(seed in any::<u64>(), r in prop::array::uniform3(-0.02f64..0.02)) {
        let (mesh, ows_a) = ows_of("cube", 300, None, seed);
        let (_, ows_b) = ows_of("cube", 300, Some([r[0], r[1], 0.03 + r[2]]), seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 1);
        let grasp = random_grasp(&mesh, 4, &mut rng);
        let cfg = QualityConfig::default();
        let a = SampledOws::new(&ows_a).unwrap().quality(&grasp, mu(), &cfg).unwrap().bounds;
        let b = SampledOws::new(&ows_b).unwrap().quality(&grasp, mu(), &cfg).unwrap().bounds;
        prop_assert!(a.lower <= b.upper * (1.0 + 1e-6) + 1e-12 && b.lower <= a.upper * (1.0 + 1e-6) + 1e-12, "{:?} vs {:?}", a, b);
    }

    /// The ellipsoid encloses the OWS, so its measure is at most the exact one; and more
    /// disturbance (gravity) never raises the exact measure.
    #[test]
    fn ellipsoid_measure_is_below_the_exact_one(seed in any::<u64>(), which in 0usize..5) {
        let name = ["cube", "cylinder", "cone", "glass", "mug"][which];
        let (mesh, ows) = ows_of(name, 300, None, seed);
        let e = OwsEllipsoid::new(&ows, None).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 2);
        let grasp = random_grasp(&mesh, 4, &mut rng);
        let cfg = QualityConfig::default();
        let approx = ows_quality(&grasp, mu(), &e, &cfg).unwrap();
        let exact = SampledOws::new(&ows).unwrap().quality(&grasp, mu(), &cfg).unwrap().bounds;
        // Grasps that are not force closure have nothing to compare; they are redrawn.
        prop_assume!(approx.quality.is_force_closure());
        let b = bounds(approx.quality).expect("force closure");
        prop_assert!(b.lower <= exact.upper * (1.0 + 1e-9), "{name}: ellipsoid {:?} above exact {:?}", b, exact);
        let mws = MassWrenchSpace::of_solid(&mesh, 500.0, 1.0).unwrap();
        let heavy = SampledOws::new(&ows.with_mass(&mws, 32)).unwrap().quality(&grasp, mu(), &cfg).unwrap().bounds;
        prop_assert!(heavy.lower <= exact.upper * (1.0 + 1e-9));
    }

    /// Rotating the object and the grasp together leaves both measures unchanged.
    #[test]
    fn rotation_invariance(seed in any::<u64>(), a in -3.0f64..3.0, b in -1.5f64..1.5, c in -3.0f64..3.0) {
        let rot = Rotation3::from_euler_angles(a, b, c);
        let shift = Vector3::new(0.1, -0.2, 0.3);
        let mesh = primitives::cone().mesh;
        let moved = mesh.transformed(&rot, &shift);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let grasp = random_grasp(&mesh, 4, &mut rng);
        let grasp_moved = grasp.transformed(&rot, &shift);
        let cfg = OwsConfig { samples: 300, reference: None, torque_length: Some(0.1) };
        let ows = ObjectWrenchSpace::sample(&mesh, &cfg, &mut ChaCha8Rng::seed_from_u64(seed ^ 3)).unwrap();
        let ows_moved = ObjectWrenchSpace::sample(&moved, &cfg, &mut ChaCha8Rng::seed_from_u64(seed ^ 3)).unwrap();
        let q = QualityConfig::default();
        let e0 = ows_quality(&grasp, mu(), &OwsEllipsoid::new(&ows, None).unwrap(), &q).unwrap().quality.bounds();
        let e1 = ows_quality(&grasp_moved, mu(), &OwsEllipsoid::new(&ows_moved, None).unwrap(), &q).unwrap().quality.bounds();
        prop_assert!(e0.lower <= e1.upper * (1.0 + 1e-6) + 1e-12 && e1.lower <= e0.upper * (1.0 + 1e-6) + 1e-12, "{:?} vs {:?}", e0, e1);
        let x0 = SampledOws::new(&ows).unwrap().quality(&grasp, mu(), &q).unwrap().bounds;
        let x1 = SampledOws::new(&ows_moved).unwrap().quality(&grasp_moved, mu(), &q).unwrap().bounds;
        prop_assert!(x0.lower <= x1.upper * (1.0 + 1e-6) + 1e-12 && x1.lower <= x0.upper * (1.0 + 1e-6) + 1e-12, "{:?} vs {:?}", x0, x1);
    }
}

#[test]
fn torque_set_of_a_solid_of_revolution_is_flat_about_its_axis() {
    // Normal forces on a surface of revolution have no torque about its axis (§6.4.2,
    // fig. 6.10). On the 128-sided tessellation the facet normals miss the axis by up to
    // π/128, so a thin axial extent remains: the shortest axis is along z and short.
    let (_, ows) = ows_of("glass", 2000, None, 4);
    let e = OwsEllipsoid::new(&ows, None).unwrap();
    let axes = e.torque_ellipsoid().axes();
    assert!(axes[2].1.z.abs() > 1.0 - 1e-6, "{:?}", axes[2]);
    assert!(axes[2].0 < 0.05 * axes[0].0, "{axes:?}");
    // An exact solid of revolution (a sampled OWS of exactly radial normals): rank 2.
    let flat: Vec<grasp::Wrench> =
        ows.wrenches().iter().map(|w| grasp::Wrench::new(w[0], w[1], w[2], w[3], w[4], 0.0)).collect();
    let e = OwsEllipsoid::new(&ObjectWrenchSpace::from_wrenches(flat, *ows.reference()), None).unwrap();
    assert_eq!(e.torque_ellipsoid().rank, 2);
    // The cube's torque set is symmetric: three similar axes.
    let (_, ows) = ows_of("cube", 4000, None, 4);
    let e = OwsEllipsoid::new(&ows, None).unwrap();
    let axes = e.torque_ellipsoid().axes();
    assert_eq!(e.torque_ellipsoid().rank, 3);
    assert!(axes[2].0 / axes[0].0 > 0.9, "{axes:?}");
    assert!((e.force_radius() - 1.0).abs() < 1e-12);
}

#[test]
fn bad_mass_parameters() {
    assert!(matches!(MassWrenchSpace::new([0.0; 3], -1.0, 9.81, 1.0), Err(Error::MassParameter { what: "mass", .. })));
    assert!(matches!(MassWrenchSpace::new([0.0; 3], 1.0, f64::NAN, 1.0), Err(Error::MassParameter { what: "g", .. })));
    let sphere = primitives::sphere().mesh;
    let open = object::Mesh::new(sphere.vertices().to_vec(), sphere.triangles()[1..].to_vec()).unwrap();
    assert!(matches!(MassWrenchSpace::of_solid(&open, 1000.0, 1.0), Err(Error::NotSolid { .. })));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    assert!(matches!(
        ObjectWrenchSpace::sample(&sphere, &OwsConfig { samples: 0, ..OwsConfig::default() }, &mut rng),
        Err(Error::NoSamples)
    ));
    // More samples than memory allows is refused at once, naming the count.
    let many = OwsConfig { samples: MAX_SAMPLES + 1, ..OwsConfig::default() };
    let e = ObjectWrenchSpace::sample(&sphere, &many, &mut rng).unwrap_err();
    assert!(matches!(e, Error::TooManySamples { samples } if samples == MAX_SAMPLES + 1), "{e}");
    assert!(e.to_string().contains(&(MAX_SAMPLES + 1).to_string()), "{e}");
}

/// The mapped measure's tolerances in N are scaled by the map's smallest singular value
/// (`OwsEllipsoid::mapped_config`), both `zero_support` and `abs_tol`, and nothing else
/// changes; with gravity the map is far from a multiple of the identity.
#[test]
fn the_mapped_tolerances_are_scaled_by_the_smallest_gain() {
    let (mesh, ows) = ows_of("cube", 400, None, 3);
    for c in [1.0, 1e6] {
        let mws = MassWrenchSpace::of_solid(&mesh, 500.0, c).unwrap();
        let e = OwsEllipsoid::new(&ows.with_mass(&mws, 64), None).unwrap();
        let gain = e.map().singular_values().min();
        let cfg = QualityConfig { zero_support: 3e-12, abs_tol: 2e-9, ..QualityConfig::default() };
        let mapped = e.mapped_config(&cfg);
        assert!((mapped.zero_support - cfg.zero_support * gain).abs() <= 1e-12 * mapped.zero_support, "c {c:e}");
        assert!((mapped.abs_tol - cfg.abs_tol * gain).abs() <= 1e-12 * mapped.abs_tol, "c {c:e}");
        assert_eq!(QualityConfig { zero_support: cfg.zero_support, abs_tol: cfg.abs_tol, ..mapped }, cfg);
        // At most the force block's gain, 1/(√2·c): far below 1 with heavy gravity.
        assert!(gain <= (1.0 + 1e-12) / (2f64.sqrt() * e.force_radius()), "c {c:e}: smallest gain {gain}");
    }
}

#[test]
fn heavy_gravity_scales_the_measure_and_keeps_the_verdict() {
    // With gravity weighted by c (about the centre of mass, so no torque), Q_BF tends to
    // a constant over c as c grows; the measure converges to it, to rel. 1e-3 at
    // c = 10⁶ and within 0.5 % at 10⁸. Beyond `MAX_AXIS_RATIO` (c about 10¹⁰ here) the map's force block is so
    // much smaller than its torque block that the support sums lose the force digits,
    // and the measure is refused with a typed error naming the ratio. Before: with
    // `abs_tol` taken in the mapped set as if it were N, the bounds at c = 10⁶ stopped
    // 0.4 % apart reported converged; from c ≈ 10¹² the measure stopped undecided, and at
    // 10²⁹⁰ it "proved" these force-closure grasps not force closure.
    let (mesh, ows) = ows_of("cube", 400, None, 3);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let cfg = QualityConfig::default();
    let mut checked = 0;
    while checked < 2 {
        let grasp = random_grasp(&mesh, 4, &mut rng);
        let at = |c: f64| {
            let mws = MassWrenchSpace::of_solid(&mesh, 500.0, c).unwrap();
            let e = OwsEllipsoid::new(&ows.with_mass(&mws, 64), None).unwrap();
            ows_quality(&grasp, mu(), &e, &cfg)
        };
        let Some(base) = bounds(at(1e3).unwrap().quality) else { continue };
        let (lo, hi) = (base.lower * 1e3, base.upper * 1e3);
        for c in [1e6, 1e8] {
            let q = at(c).unwrap().quality;
            let b = q.bounds();
            // At 10⁸ (axes 3·10⁸ apart) the hull may stop 0.2 % short of the tolerance.
            let tol = if c <= 1e6 { cfg.rel_tol } else { 5.0 * cfg.rel_tol };
            assert!(q.is_force_closure() && b.upper - b.lower <= tol * b.upper, "c {c:e}: {q:?}");
            assert!(b.lower * c <= hi * 1.01 && lo * 0.99 <= b.upper * c, "c {c:e}: {b:?} against {base:?} at 10³");
        }
        for c in [1e12, 1e290] {
            let e = at(c).unwrap_err();
            assert!(matches!(e, Error::AxisRatio { ratio } if ratio > MAX_AXIS_RATIO), "c {c:e}: {e}");
        }
        checked += 1;
    }
}

#[test]
fn a_grasp_out_of_scale_with_the_torque_length_is_refused() {
    // The OWS of the bundled sphere with λ = 0.1 m; the same grasp moved 10⁶ m away has
    // lever arms of 10⁷ torque lengths, beyond `MAX_LEVER_RATIO`: both OWS measures
    // refuse it with the typed error that names the ratio, instead of a number the hull
    // cannot resolve. The grasp in place is measured.
    let (mesh, ows) = ows_of("sphere", 300, None, 3);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let grasp = random_grasp(&mesh, 4, &mut rng);
    let far = Grasp::new(
        grasp
            .contacts()
            .iter()
            .map(|c| {
                let p = c.point();
                let n = c.normal();
                Contact::new([p.x + 1e6, p.y, p.z], [n.x, n.y, n.z]).unwrap()
            })
            .collect(),
    )
    .unwrap();
    let cfg = QualityConfig::default();
    let e = OwsEllipsoid::new(&ows, None).unwrap();
    let sampled = SampledOws::new(&ows).unwrap();
    assert!(ows_quality(&grasp, mu(), &e, &cfg).is_ok());
    assert!(sampled.quality(&grasp, mu(), &cfg).is_ok());
    for err in [ows_quality(&far, mu(), &e, &cfg).unwrap_err(), sampled.quality(&far, mu(), &cfg).unwrap_err()] {
        let Error::Wrench(wrench::Error::LeverRatio { ratio, .. }) = err else { panic!("{err:?}") };
        assert!(ratio > wrench::MAX_LEVER_RATIO, "{ratio}");
        assert!(err.to_string().contains("torque lengths"), "{err}");
    }
}

#[test]
fn any_finite_grasp_gets_a_consistent_ows_answer_or_a_typed_error() {
    // The OWS of the bundled cylinder (λ = 0.1 m) against 600 random grasps of 1 to 6
    // contacts: positions from 10⁻³⁰⁰ to 10³⁰⁰ m about the object (most near its size),
    // normals with components of wildly different sizes, μ from 10⁻⁶ to 10⁶, goals of
    // every kind. Each must give a typed error, consistent certified bounds, or a unit
    // witness of the grasp's own wrench space with a zero support, from the ellipsoid
    // measure; a typed error or consistent bounds from the sampled OWS measure (every
    // fourth case).
    let (_, ows) = ows_of("cylinder", 300, None, 5);
    let e = OwsEllipsoid::new(&ows, None).unwrap();
    let sampled = SampledOws::new(&ows).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let (mut errors, mut nfc, mut fc, mut refused, mut unresisted) = (0, 0, 0, 0, 0);
    for case in 0..600 {
        let (scale, spread) =
            if rng.random_bool(0.8) { (0.05, 0) } else { (10f64.powi(rng.random_range(-300..=300)), 4) };
        let k = rng.random_range(1..=6);
        let contacts = wrench::testing::wild_contacts(&mut rng, k, scale, spread, if spread > 0 { 300 } else { 1 });
        let Ok(contacts) = contacts else {
            refused += 1;
            continue;
        };
        let grasp = Grasp::new(contacts).unwrap();
        let friction = Friction::new(10f64.powf(rng.random_range(-6.0..6.0))).unwrap();
        let goal = match rng.random_range(0..3) {
            0 => wrench::Goal::Value,
            1 => wrench::Goal::ForceClosure,
            _ => wrench::Goal::Histogram { bin_width: 0.005, threshold: 0.05 },
        };
        let config = QualityConfig { goal, ..QualityConfig::default() };
        let what = format!("case {case}: {grasp:?}, {friction:?}, {goal:?}");
        match ows_quality(&grasp, friction, &e, &config) {
            Err(err) => {
                assert!(!err.to_string().is_empty(), "{what}");
                errors += 1;
            }
            Ok(r) => match r.quality {
                Quality::NotForceClosure(w) => {
                    // The witness is one of the grasp's own wrench space, which reaches
                    // no further along it than its support, to rounding.
                    assert!((w.direction.norm() - 1.0).abs() < 1e-9, "{what}: {w:?}");
                    let reference = e.reference();
                    let gws = wrench::GraspWrenchSpace::new(&grasp, friction, reference);
                    let radius: f64 =
                        grasp.contacts().iter().map(|c| 1.0 + 3.0 * reference.lever(&c.point()).amax()).sum();
                    let slack = 1e3 * wrench::POINT_ROUNDING * radius;
                    assert!(w.support <= slack, "{what}: {w:?}");
                    let (h, _) = wrench::Support::support(&gws, &w.direction);
                    assert!(h <= w.support + slack, "{what}: {w:?}, support {h:e} along it");
                    nfc += 1;
                }
                q => {
                    let b = q.bounds();
                    assert!(b.lower.is_finite() && b.lower >= 0.0 && b.lower <= b.upper, "{what}: {q:?}");
                    fc += usize::from(q.is_force_closure());
                }
            },
        }
        if case % 4 == 0 {
            match sampled.quality(&grasp, friction, &QualityConfig::default()) {
                Err(err) => assert!(!err.to_string().is_empty(), "{what}"),
                Ok(t) => {
                    for b in t.per_task.iter().chain([&t.bounds]) {
                        assert!(
                            b.lower.is_finite() && b.lower >= 0.0 && b.lower <= b.upper * (1.0 + 1e-9),
                            "{what}: {t:?}"
                        );
                    }
                    if let Some(wrench::Unresisted { task, witness: w }) = t.unresisted {
                        // A witness of the grasp's own wrench space about the OWS's
                        // reference, along which the unresisted task wrench points out.
                        let reference = sampled.reference();
                        let gws = wrench::GraspWrenchSpace::new(&grasp, friction, reference);
                        let radius: f64 =
                            grasp.contacts().iter().map(|c| 1.0 + 3.0 * reference.lever(&c.point()).amax()).sum();
                        let (h, _) = wrench::Support::support(&gws, &w.direction);
                        assert!(w.direction.dot(&sampled.tasks()[task]) > 0.0, "{what}: {t:?}");
                        assert!(h <= w.support + wrench::POINT_ROUNDING * radius, "{what}: {t:?}, support {h:e}");
                        unresisted += 1;
                    }
                }
            }
        }
    }
    println!(
        "{errors} errors, {nfc} not force closure, {fc} force closure, {refused} refused, {unresisted} unresisted"
    );
    assert!(
        errors >= 20 && nfc >= 50 && fc >= 50 && refused >= 5 && unresisted >= 10,
        "{errors} {nfc} {fc} {refused} {unresisted}"
    );
}

/// The OWS's disturbances push into the surface, along −n (eq. 6.4): on a regular
/// tetrahedron, whose face normals have no opposites, every sampled force is minus
/// one face's outward normal, and its torque is `(c − r) × f / λ` for a point `c` on
/// that face's plane within the tetrahedron's circumscribed ball. (Symmetric test
/// objects cannot tell the sign: a box's OWS is its own negative.)
#[test]
fn ows_forces_push_into_the_surface() {
    let s = 0.05;
    let corners = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
    let vertices: Vec<nalgebra::Point3<f64>> =
        corners.iter().map(|c| nalgebra::Point3::from(Vector3::from(*c) * s)).collect();
    // Each face wound so that its normal points away from the centre (the origin).
    let mut triangles = Vec::new();
    let mut normals = Vec::new();
    for skip in 0..4u32 {
        let mut t: Vec<u32> = (0..4).filter(|&i| i != skip).collect();
        let [a, b, c] = [0, 1, 2].map(|k| vertices[t[k] as usize].coords);
        let mut n = (b - a).cross(&(c - a)).normalize();
        if n.dot(&a) < 0.0 {
            t.swap(1, 2);
            n = -n;
        }
        triangles.push([t[0], t[1], t[2]]);
        normals.push((n, n.dot(&a)));
    }
    let mesh = object::Mesh::new(vertices, triangles).unwrap();
    let (r, length) = ([0.01, -0.02, 0.005], 0.1);
    let config = OwsConfig { samples: 400, reference: Some(r), torque_length: Some(length) };
    let ows = ObjectWrenchSpace::sample(&mesh, &config, &mut ChaCha8Rng::seed_from_u64(5)).unwrap();
    let r = Vector3::from(r);
    let mut faces = [0usize; 4];
    for w in ows.wrenches() {
        let f = Vector3::new(w[0], w[1], w[2]);
        let tau = Vector3::new(w[3], w[4], w[5]) * length;
        let i = (0..4)
            .find(|&i| (f + normals[i].0).norm() < 1e-12)
            .unwrap_or_else(|| panic!("{f:?} is no inward face normal"));
        faces[i] += 1;
        // `τ = (c − r) × f` for some `c` with `n·c = d` on that face: the point of the
        // line `r + f × τ / ‖f‖² + t·f` on the face's plane.
        let (n, d) = normals[i];
        let base = r + f.cross(&tau) / f.norm_squared();
        let c = base + f * ((d - n.dot(&base)) / n.dot(&f));
        assert!(((c - r).cross(&f) - tau).norm() < 1e-12, "{w:?}");
        assert!(c.norm() <= 3f64.sqrt() * s * (1.0 + 1e-9), "the point {c:?} is off the tetrahedron");
    }
    assert!(faces.iter().all(|&k| k > 50), "{faces:?}");
}

/// The MWS samples (eq. 6.5): gravity of the largest force `c·mass·g` in every
/// direction, acting at the centre of mass, spread evenly over the sphere (every
/// direction within 0.2 rad of a sample, for 500 samples).
#[test]
fn mws_samples_are_the_largest_gravity_force_in_every_direction() {
    let (com, mass, g, c) = ([0.01, 0.02, -0.03], 0.3, 9.81, 0.5);
    let mws = MassWrenchSpace::new(com, mass, g, c).unwrap();
    assert!((mws.radius() - c * mass * g).abs() <= 1e-15 * mws.radius(), "{}", mws.radius());
    let reference = grasp::TorqueReference::new([0.0, -0.01, 0.02], 0.07).unwrap();
    let samples = mws.samples(500, &reference);
    assert_eq!(samples.len(), 500);
    let lever = Vector3::from(com) - Vector3::new(0.0, -0.01, 0.02);
    let mut directions = Vec::new();
    for w in &samples {
        let f = Vector3::new(w[0], w[1], w[2]);
        let tau = Vector3::new(w[3], w[4], w[5]) * 0.07;
        assert!((f.norm() - mws.radius()).abs() <= 1e-12 * mws.radius(), "{w:?}");
        assert!((lever.cross(&f) - tau).norm() <= 1e-12, "{w:?}");
        directions.push(f.normalize());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..2000 {
        let d = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0f64));
        if d.norm() < 1e-3 {
            continue;
        }
        let d = d.normalize();
        let nearest = directions.iter().map(|u| u.dot(&d)).fold(f64::NEG_INFINITY, f64::max);
        assert!(nearest >= 0.2f64.cos(), "no sample within 0.2 rad of {d:?} ({:.3} rad)", nearest.acos());
    }
}
