use super::*;
use crate::stages::ConeHeuristic;
use grasp::{Contact, Friction, Grasp, GraspFilter, Quality, QualityEvaluator, TorqueReference};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The DLR Hand II on `objects/<object>.obj` with these options.
fn setup_with(object: &str, options: SetupOptions) -> Setup {
    Setup::load(&root().join("hands/dlr_hand_ii"), &root().join(format!("objects/{object}.obj")), options).unwrap()
}

fn setup(object: &str) -> Setup {
    setup_with(object, SetupOptions::default())
}

/// The DLR Hand II on `objects/<object>.obj`, planning above its human grasp's quality.
fn above_human(object: &str) -> Setup {
    let human = root().join(format!("objects/{object}.human.json"));
    setup_with(object, SetupOptions { min_quality: MinQuality::Human(human), ..SetupOptions::default() })
}

fn config(grasps: usize, max_candidates: u64, threads: usize) -> PlanConfig {
    PlanConfig {
        grasps,
        time_limit: Duration::from_secs(600),
        max_candidates,
        seed: 1,
        threads,
        record_rejections: true,
    }
}

/// Recomputes every stage of an accepted grasp from scratch, with objects built here
/// and not taken from the planner.
fn recheck(s: &Setup, g: &PlannedGrasp) {
    let options = SetupOptions::default();
    let (mesh, report) = load_object(&s.object_path, 1.0).unwrap();
    assert!(report.is_closed_solid());
    let contacts = g.grasp.contacts();
    // The contacts lie on the surface.
    let collider = collision::ObjectCollider::new(&mesh).unwrap();
    for (i, c) in contacts.iter().enumerate() {
        let d = collider.signed_distance(&c.point());
        assert!(d.abs() < 1e-6, "contact {i} is {d} m off the surface");
    }
    // Quality: a fresh OWS ellipsoid with the same samples, and Q_BF against it.
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(options.ows_seed);
    let cfg = ows_ellipsoid::OwsConfig { samples: options.ows_samples, reference: None, torque_length: None };
    let ows = ows_ellipsoid::ObjectWrenchSpace::sample(&mesh, &cfg, &mut rng).unwrap();
    let ellipsoid = ows_ellipsoid::OwsEllipsoid::new(&ows, None).unwrap();
    let friction = Friction::new(options.mu).unwrap();
    let q = ows_ellipsoid::ows_quality(&g.grasp, friction, &ellipsoid, &wrench::QualityConfig::default()).unwrap();
    let Quality::ForceClosure(b) = q.quality else { panic!("candidate {} is not force closure: {q:?}", g.candidate) };
    assert!(b.lower > s.min_quality, "Q {b:?} not above {}", s.min_quality);
    assert!(
        b.lower <= g.quality.upper * (1.0 + 1e-9) && g.quality.lower <= b.upper * (1.0 + 1e-9),
        "{b:?} vs {:?}",
        g.quality
    );
    // The planner's bounds are the re-measurement's, to its tolerance (the screening
    // stops as soon as the threshold is passed).
    let tolerance = (options.rel_tol * g.quality.upper).max(wrench::QualityConfig::default().abs_tol);
    assert!(g.quality.gap() <= tolerance * (1.0 + 1e-9), "{:?} wider than {tolerance}", g.quality);
    // Force closure also about the centre of mass with the unit-ball TWS.
    let com = mesh.mass_properties().center_of_mass;
    let sphere =
        wrench::SphereEvaluator::new(friction, TorqueReference::new(com.into(), 0.1).unwrap(), wrench::Method::Exact)
            .unwrap();
    assert!(sphere.quality(&g.grasp).quality.is_force_closure());
    // IK: the posed pads touch the contacts, facing in, within the joint limits.
    let hand = load_hand(&s.hand_path).unwrap();
    let c = &g.configuration;
    assert!(hand.model.within_limits(&c.joints, 1e-9).unwrap());
    let tol = options.ik;
    let poses = hand.model.forward(&c.joints).unwrap();
    for (i, (contact, &finger)) in contacts.iter().zip(&c.assignment).enumerate() {
        let finger = &hand.fingers[finger];
        // Recomputed from the sidecar's tip geometry, not through `Finger::miss`.
        let (centre, offset, direction, cone) = match finger.spec.tip {
            hand_kinematics::Tip::Pad { point, normal, .. } => (point, 0.0, Some(normal), tol.normal_tolerance),
            hand_kinematics::Tip::Rounded { center, radius, normal, cone } => (center, radius, Some(normal), cone),
            hand_kinematics::Tip::Sphere { center, radius } => (center, radius, None, std::f64::consts::PI),
        };
        let link = c.object_from_palm * poses[finger.link];
        let at = link * nalgebra::Point3::from(centre);
        let miss = (at - (contact.point() + contact.normal().into_inner() * offset)).norm();
        assert!(miss <= tol.position_tolerance * (1.0 + 1e-6), "contact {i}: fingertip {miss} m away");
        if let Some(d) = direction {
            let facing = link.rotation * nalgebra::Vector3::from(d).normalize();
            let angle = facing.dot(&-contact.normal().into_inner()).clamp(-1.0, 1.0).acos();
            assert!(angle <= cone + 1e-9, "contact {i}: tip {}° off", angle.to_degrees());
        }
    }
    // Constraints: every pair of contacts within the hand's span.
    for (i, a) in contacts.iter().enumerate() {
        for (j, b) in contacts.iter().enumerate().skip(i + 1) {
            let d = (a.point() - b.point()).norm();
            let k = &hand.constraints;
            assert!(d >= k.min_contact_distance && d <= k.max_contact_distance, "contacts {i} and {j}: {d} m apart");
        }
    }
    // Collision: a fresh checker's full report has no collision on any link.
    let checker = collision::Checker::from_mesh(hand.clone(), &mesh).unwrap();
    for link in checker.report(&g.grasp, c).unwrap() {
        assert!(link.collision.is_none(), "{:?}", link.collision);
    }
    // Edges: brute force over every mesh edge whose two triangles' normals differ by
    // more than the sharp angle, or that has not two triangles.
    let mut edges: std::collections::HashMap<(u32, u32), Vec<usize>> = Default::default();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let cos = options.sharp_angle.cos();
    for ((a, b), ts) in edges {
        let sharp = match ts[..] {
            [s, t] => {
                let (n, m) = (mesh.area_normal(s), mesh.area_normal(t));
                n.norm() > 0.0 && m.norm() > 0.0 && n.dot(&m) / (n.norm() * m.norm()) < cos
            }
            _ => true,
        };
        if !sharp {
            continue;
        }
        let (pa, pb) = (mesh.vertices()[a as usize], mesh.vertices()[b as usize]);
        for (i, contact) in contacts.iter().enumerate() {
            let p = contact.point();
            let d = pb - pa;
            let t = ((p - pa).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            let dist = (p - (pa + d * t)).norm();
            assert!(dist >= options.edge_distance, "contact {i} is {dist} m from a sharp edge");
        }
    }
}

/// Both generators: the hand's, and the chapter's uniform contacts, which leave every
/// stage something to reject.
#[test]
fn every_accepted_grasp_passes_an_independent_recheck() {
    for (object, generator) in
        [("bottle", Generator::Hand), ("cylinder", Generator::Hand), ("cube", Generator::Uniform)]
    {
        let s = setup_with(object, SetupOptions { generator, ..SetupOptions::default() });
        let plan = s.planner().unwrap().plan(&config(2, 3000, 0)).unwrap();
        assert!(!plan.grasps.is_empty(), "{object}: {:?}", plan.diagnosis());
        for g in &plan.grasps {
            recheck(&s, g);
        }
        // Ranked by quality.
        assert!(plan.grasps.windows(2).all(|w| w[0].quality.lower >= w[1].quality.lower));
        // The counters add up: what a stage passes, the next one tries.
        for w in plan.stages[..STAGE_NAMES.len()].windows(2) {
            assert_eq!(w[0].passed, w[1].tried, "{} → {}", w[0].name, w[1].name);
        }
        assert_eq!(plan.stages[0].tried, plan.candidates);
        assert_eq!(plan.rejected.len() as u64, plan.candidates - plan.grasps.len() as u64);
        // Every stage that ran took time, and the CPU time of the candidates read fits in
        // the run's wall time on all its threads.
        let threads = std::thread::available_parallelism().unwrap().get() as f64;
        for st in &plan.stages {
            assert!(st.seconds >= 0.0 && (st.tried == 0 || st.seconds > 0.0), "{object}: {st:?}");
        }
        let cpu: f64 = plan.stages.iter().map(|st| st.seconds).sum();
        assert!(cpu <= plan.elapsed.as_secs_f64() * threads, "{object}: {cpu} s");
        // The examples are the first distinct reasons, at most EXAMPLES of them.
        for st in &plan.stages {
            let distinct: std::collections::HashSet<&String> = st.examples.iter().collect();
            assert!(st.examples.len() <= EXAMPLES && distinct.len() == st.examples.len(), "{object}: {st:?}");
        }
        match generator {
            Generator::Uniform => {
                assert!(plan.stages.iter().any(|st| st.examples.len() == EXAMPLES), "{object}: {:?}", plan.stages)
            }
            // The hand's generator places its contacts within the hand's span and clear
            // of the edges, so those stages have nothing to reject.
            Generator::Hand => {
                for k in [Stage::Constraints, Stage::Edges] {
                    let st = &plan.stages[k as usize];
                    assert_eq!(st.tried, st.passed, "{object}: {st:?}");
                }
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_plan_on_any_thread_count() {
    let s = setup("bottle");
    let planner = s.planner().unwrap();
    let a = planner.plan(&config(200, 120, 1)).unwrap();
    let b = planner.plan(&config(200, 120, 2)).unwrap();
    assert_eq!(a.candidates, 120);
    let key = |p: &Plan| {
        (
            p.grasps.iter().map(|g| (g.candidate, g.quality.lower.to_bits())).collect::<Vec<_>>(),
            p.rejected.iter().map(|r| (r.candidate, r.stage, r.reason.clone())).collect::<Vec<_>>(),
            p.stages.iter().map(|s| (s.tried, s.passed)).collect::<Vec<_>>(),
        )
    };
    assert_eq!(key(&a), key(&b));
    // The hand generator's yield, a floor well below what it gives now (at 32693ee: 118
    // of 120 candidates generated, 54 of 54 reached by the IK, 51 of 54 clear, 51
    // accepted): its search steers clear of collisions and unreachable poses, which the
    // later stages would otherwise reject. Deterministic: the run is seeded.
    let rate = |k: Stage| a.stages[k as usize].passed as f64 / a.stages[k as usize].tried.max(1) as f64;
    assert!(rate(Stage::Contacts) >= 0.9 && rate(Stage::Ik) >= 0.9 && rate(Stage::Collision) >= 0.8, "{:?}", a.stages);
    assert!(a.grasps.len() >= 30, "{} of 120 accepted", a.grasps.len());
    // Another seed draws other candidates.
    let c = planner.plan(&PlanConfig { seed: 2, ..config(200, 120, 2) }).unwrap();
    assert_ne!(key(&a).1, key(&c).1);
}

/// With point contacts (the sidecar's soft pads overridden by `torsion: 0`), a
/// parallel jaw cannot grasp, and the planner says why.
#[test]
fn a_two_finger_gripper_with_point_contacts_is_told_why_it_finds_nothing() {
    for generator in [Generator::Uniform, Generator::Hand] {
        let s = Setup::load(
            &root().join("hands/parallel_jaw"),
            &root().join("objects/cube.obj"),
            SetupOptions { generator, torsion: Some(0.0), ..SetupOptions::default() },
        )
        .unwrap();
        assert_eq!(s.friction, grasp::Friction::new(0.5).unwrap());
        let plan = s.planner().unwrap().plan(&config(1, 200, 0)).unwrap();
        assert!(plan.grasps.is_empty());
        let why = plan.diagnosis().unwrap();
        assert!(why.contains("force_closure") && why.contains("one line"), "{generator:?}: {why}");
    }
}

/// The bundled parallel jaw's soft pads (its sidecar's `torsion`, 2 mm) grasp the cube,
/// the cylinder and the bottle: each grasp reachable and clear, force closure with soft
/// fingers, and (recomputed here with the same contacts) not with point contacts.
#[test]
fn a_parallel_jaw_grasps_with_soft_pads() {
    for object in ["cube", "cylinder", "bottle"] {
        let s = Setup::load(
            &root().join("hands/parallel_jaw"),
            &root().join(format!("objects/{object}.obj")),
            SetupOptions::default(),
        )
        .unwrap();
        assert_eq!(s.friction, grasp::Friction::soft(0.5, 0.002).unwrap(), "{object}");
        let plan = s.planner().unwrap().plan(&config(3, 300, 2)).unwrap();
        assert!(plan.grasps.len() == 3, "{object}: {:?}", plan.diagnosis());
        let checker = s.checker.as_ref().unwrap();
        for g in &plan.grasps {
            assert_eq!(g.grasp.len(), 2);
            assert!(g.quality.lower > 0.0, "{object}: {:?}", g.quality);
            assert!(s.measure(&g.grasp).is_force_closure());
            for link in checker.report(&g.grasp, &g.configuration).unwrap() {
                assert!(link.collision.is_none(), "{object}: {:?}", link.collision);
            }
            let point =
                wrench::SphereEvaluator::new(grasp::Friction::new(0.5).unwrap(), s.reference, wrench::Method::Exact)
                    .unwrap()
                    .try_quality(&g.grasp)
                    .unwrap();
            assert!(matches!(point.quality, grasp::Quality::NotForceClosure(_)), "{object}: {point:?}");
        }
    }
}

#[test]
fn a_time_limit_stops_the_run_and_keeps_a_prefix() {
    let s = setup("bottle");
    let plan = s
        .planner()
        .unwrap()
        .plan(&PlanConfig { time_limit: Duration::from_millis(50), ..config(1000, u64::MAX, 2) })
        .unwrap();
    assert_eq!(plan.stop, StopReason::TimeLimit);
    let mut seen: Vec<u64> =
        plan.rejected.iter().map(|r| r.candidate).chain(plan.grasps.iter().map(|g| g.candidate)).collect();
    seen.sort();
    assert_eq!(seen, (0..plan.candidates).collect::<Vec<_>>());
}

#[test]
fn bad_input_gets_a_typed_error_naming_it() {
    let hands = root().join("hands");
    let objects = root().join("objects");
    let text = |r: Result<Setup, Error>| match r {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    let o = SetupOptions::default;
    let e = text(Setup::load(&hands.join("no_such_hand"), &objects.join("glass.obj"), o()));
    assert!(e.contains("no_such_hand") && e.contains("does not exist"), "{e}");
    let e = text(Setup::load(&hands.join("dlr_hand_ii"), &objects.join("nothing.obj"), o()));
    assert!(e.contains("nothing.obj"), "{e}");
    // A URDF without its sidecar.
    let e = text(Setup::load(&hands.join("dlr_hand_ii/dlr_hand_ii.urdf"), &objects.join("glass.obj"), o()));
    assert!(e.contains("no sidecar"), "{e}");
    let dir = std::env::temp_dir().join(format!("planner-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(hands.join("dlr_hand_ii/dlr_hand_ii.urdf"), dir.join("hand.urdf")).unwrap();
    let e = text(Setup::load(&dir, &objects.join("glass.obj"), o()));
    assert!(e.contains("no sidecar"), "{e}");
    // An open mesh when the OWS needs the volume; with the sphere TWS it plans.
    let open = dir.join("open.obj");
    let cube = std::fs::read_to_string(objects.join("cube.obj")).unwrap();
    let mut lines: Vec<&str> = cube.lines().collect();
    let last_face = lines.iter().rposition(|l| l.starts_with("f ")).unwrap();
    lines.remove(last_face);
    std::fs::write(&open, lines.join("\n")).unwrap();
    let e = text(Setup::load(&hands.join("dlr_hand_ii"), &open, o()));
    assert!(e.contains("not a closed solid") && e.contains("open.obj") && e.contains("boundary_edges: 3"), "{e}");
    assert!(Setup::load(&hands.join("dlr_hand_ii"), &open, SetupOptions { tws: TaskSpace::Sphere, ..o() }).is_ok());
    for (what, opts) in [
        ("mu is 0; it must be a positive, finite number", SetupOptions { mu: 0.0, ..o() }),
        ("mu is -0.5; it must be a positive, finite number", SetupOptions { mu: -0.5, ..o() }),
        ("mu is NaN; it must be a positive, finite number", SetupOptions { mu: f64::NAN, ..o() }),
        ("mu is inf; it must be a positive, finite number", SetupOptions { mu: f64::INFINITY, ..o() }),
        ("scale is 0; it must be a positive, finite number", SetupOptions { scale: 0.0, ..o() }),
        ("scale is -1; it must be a positive, finite number", SetupOptions { scale: -1.0, ..o() }),
        ("scale is inf; it must be a positive, finite number", SetupOptions { scale: f64::INFINITY, ..o() }),
        ("min quality is -1", SetupOptions { min_quality: MinQuality::Value(-1.0), ..o() }),
        ("min quality is inf", SetupOptions { min_quality: MinQuality::Value(f64::INFINITY), ..o() }),
        ("rel_tol is 1;", SetupOptions { rel_tol: 1.0, ..o() }),
        ("edge distance", SetupOptions { edge_distance: -1.0, ..o() }),
        ("min quality", SetupOptions { min_quality: MinQuality::Value(f64::NAN), ..o() }),
        ("rel_tol", SetupOptions { rel_tol: 1.5, ..o() }),
        ("rel_tol", SetupOptions { rel_tol: 0.0, ..o() }),
        (
            "torsional friction must be finite and at least 0 m, got -0.001",
            SetupOptions { torsion: Some(-1e-3), ..o() },
        ),
        (
            "torsional friction must be finite and at least 0 m, got NaN",
            SetupOptions { torsion: Some(f64::NAN), ..o() },
        ),
    ] {
        let e = text(Setup::load(&hands.join("dlr_hand_ii"), &objects.join("cube.obj"), opts));
        assert!(e.contains(what), "{e}");
    }
    let zero = Setup::load(
        &hands.join("dlr_hand_ii"),
        &objects.join("cube.obj"),
        SetupOptions { min_quality: MinQuality::Value(0.0), ..o() },
    )
    .unwrap();
    assert_eq!(zero.min_quality, 0.0);
    let e = text(Setup::load(
        &hands.join("dlr_hand_ii"),
        &objects.join("cube.obj"),
        SetupOptions { min_quality: MinQuality::Human(dir.join("none.json")), ..o() },
    ));
    assert!(e.contains("none.json"), "{e}");
    // A zero time limit, zero grasps.
    let s = setup("cube");
    let p = s.planner().unwrap();
    let e = p.plan(&PlanConfig { time_limit: Duration::ZERO, ..PlanConfig::default() }).unwrap_err().to_string();
    assert!(e.contains("time limit is 0 s"), "{e}");
    let e = p.plan(&PlanConfig { grasps: 0, ..PlanConfig::default() }).unwrap_err().to_string();
    assert!(e.contains("grasps is 0"), "{e}");
    let e = p.plan(&PlanConfig { threads: 100_000, ..PlanConfig::default() }).unwrap_err().to_string();
    assert!(e.contains("threads is 100000") && e.contains(&format!("at most {}", grasp::MAX_THREADS)), "{e}");
    assert!(PlanConfig { threads: grasp::MAX_THREADS, ..PlanConfig::default() }.validate().is_ok());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn better_than_human_sets_the_threshold_to_the_human_grasp() {
    let s = above_human("cylinder");
    let h = s.human.as_ref().unwrap();
    assert_eq!(s.min_quality, h.quality.upper);
    let g = read_first_grasp(&root().join("objects/cylinder.human.json")).unwrap();
    let Quality::ForceClosure(b) = s.measure(&g) else { panic!() };
    assert_eq!(b, h.quality);
    // The measure keeps the option's tolerance, here finer than the default.
    let fine = setup_with("cylinder", SetupOptions { rel_tol: 1e-7, ..SetupOptions::default() });
    let Quality::ForceClosure(f) = fine.measure(&g) else { panic!() };
    assert!(f.gap() <= 1e-7 * f.upper && b.gap() > 1e-7 * b.upper, "{f:?}, {b:?}");
}

#[test]
fn plan_files_round_trip_with_joint_names() {
    let s = setup("bottle");
    let plan = s.planner().unwrap().plan(&config(1, 3000, 0)).unwrap();
    let file = PlanFile::new(&s, &plan, 1);
    let text = serde_json::to_string(&file).unwrap();
    let back: PlanFile = serde_json::from_str(&text).unwrap();
    assert_eq!(back, file);
    let q = back.joint_vector(0, &s.hand.model).unwrap();
    assert_eq!(q, plan.grasps[0].configuration.joints);
    let pose = back.grasps[0].palm_pose.isometry().unwrap();
    assert!(
        (pose.translation.vector - plan.grasps[0].configuration.object_from_palm.translation.vector).norm() < 1e-12
    );
    assert_eq!(back.grasps[0].contacts[0].finger.as_deref(), Some("thumb"));
    for (rotation, translation) in [
        ([0.0; 4], [0.0; 3]),
        ([1e-9, 0.0, 0.0, 0.0], [0.0; 3]),
        ([0.0, 0.0, 0.0, 1.0], [f64::NAN, 0.0, 0.0]),
        ([0.0, 0.0, f64::INFINITY, 1.0], [0.0; 3]),
    ] {
        let pose = PoseSpec { translation, rotation_xyzw: rotation };
        let e = pose.isometry().unwrap_err().to_string();
        assert!(e.contains("is not a finite pose"), "{e}");
    }
    // A quaternion just over the smallest norm is normalised, here to the identity.
    let small = PoseSpec { translation: [0.0; 3], rotation_xyzw: [0.0, 0.0, 0.0, 2e-9] }.isometry().unwrap();
    assert!(small.rotation.angle() < 1e-12);
    let mut bad = back.clone();
    bad.grasps[0].joints.insert("elbow".into(), 0.0);
    assert!(bad.joint_vector(0, &s.hand.model).unwrap_err().to_string().contains("elbow"));
}

#[test]
fn the_render_draws_every_part_and_the_gltf_holds_them() {
    let s = setup("bottle");
    let plan = s.planner().unwrap().plan(&config(1, 3000, 0)).unwrap();
    let scene = render::Scene::of_grasp(&s, &plan.grasps[0]).unwrap();
    let links_with_shapes = s.hand.model.links().iter().filter(|l| !l.collision.is_empty()).count();
    assert_eq!(scene.parts.len(), 1 + links_with_shapes + s.hand.fingers.len());
    // Each finger's cone has its own colour, drawn over the rest; a link of one finger
    // only is that colour lightened, (c + 1/2)/2, and the palm's links are grey.
    let part = |name: &str| scene.parts.iter().find(|p| p.name == name).unwrap();
    let cones: Vec<&render::Part> = s.hand.fingers.iter().map(|f| part(&format!("cone {}", f.spec.name))).collect();
    for (i, a) in cones.iter().enumerate() {
        assert!(a.overlay && cones[..i].iter().all(|b| b.color != a.color), "{}: {:?}", a.name, a.color);
    }
    let (owned, palm) = crate::stages::link_owners(&s.hand);
    for (l, link) in s.hand.model.links().iter().enumerate().filter(|(_, l)| !l.collision.is_empty()) {
        let p = part(&link.name);
        assert!(!p.overlay, "{}", link.name);
        let expected = match owned.iter().position(|own| own[l]) {
            Some(f) => cones[f].color.map(|c| 0.5 * c + 0.25),
            None => {
                assert!(palm[l], "{}", link.name);
                [0.35, 0.35, 0.38]
            }
        };
        assert_eq!(p.color, expected, "{}", link.name);
    }
    let image = scene.render(160, 120);
    assert_eq!(image.len(), 160 * 120 * 3);
    let white = image.chunks(3).filter(|p| p == &[255, 255, 255]).count();
    assert!(white > 160 * 120 / 4 && white < 160 * 120, "{white} white pixels");
    let doc: serde_json::Value = serde_json::from_str(&scene.to_gltf()).unwrap();
    assert_eq!(doc["meshes"].as_array().unwrap().len(), scene.parts.len());
    let len = doc["buffers"][0]["byteLength"].as_u64().unwrap();
    let triangles: usize = scene.parts.iter().map(|p| p.triangles.len()).sum();
    assert_eq!(len as usize, triangles * 3 * 2 * 12);
    assert_eq!(render::base64(b"foobar"), "Zm9vYmFy");
    assert_eq!(render::base64(b"fo"), "Zm8=");
    check_gltf(&scene);
}

/// Standard base64 (RFC 4648) decoded, for the glTF buffer.
fn unbase64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = Vec::new();
    for chunk in text.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk[..4 - pad].iter().enumerate().fold(0u32, |n, (i, &c)| n | (value(c) as u32) << (18 - 6 * i));
        out.extend(&n.to_be_bytes()[1..4 - pad]);
    }
    out
}

/// Reads a scene's glTF back: each part's positions are its triangles' corners in f32,
/// its normals the unit normals of their windings, its bounds those of its positions,
/// and the root node turns the object frame's z up into glTF's y up.
fn check_gltf(scene: &render::Scene) {
    let doc: serde_json::Value = serde_json::from_str(&scene.to_gltf()).unwrap();
    let uri = doc["buffers"][0]["uri"].as_str().unwrap();
    let buffer = unbase64(uri.strip_prefix("data:application/octet-stream;base64,").unwrap());
    assert_eq!(buffer.len() as u64, doc["buffers"][0]["byteLength"].as_u64().unwrap());
    let floats = |accessor: u64| -> Vec<[f32; 3]> {
        let a = &doc["accessors"][accessor as usize];
        assert_eq!((a["componentType"].as_u64(), a["type"].as_str()), (Some(5126), Some("VEC3")));
        let view = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let start = view["byteOffset"].as_u64().unwrap() as usize;
        let bytes = &buffer[start..start + view["byteLength"].as_u64().unwrap() as usize];
        let values: Vec<f32> = bytes.chunks(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
        assert_eq!(values.len() as u64, 3 * a["count"].as_u64().unwrap());
        values.chunks(3).map(|v| [v[0], v[1], v[2]]).collect()
    };
    for (i, part) in scene.parts.iter().enumerate() {
        let mesh = &doc["meshes"][i];
        assert_eq!(mesh["name"], part.name.as_str());
        let primitive = &mesh["primitives"][0];
        let positions = floats(primitive["attributes"]["POSITION"].as_u64().unwrap());
        let normals = floats(primitive["attributes"]["NORMAL"].as_u64().unwrap());
        let corners: Vec<[f32; 3]> =
            part.triangles.iter().flatten().map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
        assert_eq!(positions, corners, "{}", part.name);
        for (t, n) in part.triangles.iter().zip(normals.chunks(3)) {
            let Some(winding) = (t[1] - t[0]).cross(&(t[2] - t[0])).try_normalize(1e-18) else { continue };
            for m in n {
                let m = nalgebra::Vector3::new(m[0] as f64, m[1] as f64, m[2] as f64);
                assert!((m - winding).norm() < 1e-6, "{}: normal {m:?}, winding {winding:?}", part.name);
            }
        }
        let accessor = &doc["accessors"][primitive["attributes"]["POSITION"].as_u64().unwrap() as usize];
        for k in 0..3 {
            let lo = positions.iter().map(|p| p[k]).fold(f32::INFINITY, f32::min);
            let hi = positions.iter().map(|p| p[k]).fold(f32::NEG_INFINITY, f32::max);
            assert_eq!((accessor["min"][k].as_f64(), accessor["max"][k].as_f64()), (Some(lo as f64), Some(hi as f64)));
        }
        let material = &doc["materials"][primitive["material"].as_u64().unwrap() as usize];
        let color: Vec<f64> =
            (0..3).map(|k| material["pbrMetallicRoughness"]["baseColorFactor"][k].as_f64().unwrap()).collect();
        assert_eq!(color, part.color, "{}", part.name);
    }
    let root = &doc["nodes"][doc["scenes"][0]["nodes"][0].as_u64().unwrap() as usize];
    let q: Vec<f64> = (0..4).map(|k| root["rotation"][k].as_f64().unwrap()).collect();
    let turn = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]));
    assert!((turn * nalgebra::Vector3::z() - nalgebra::Vector3::y()).norm() < 1e-12, "{q:?}");
    let children: Vec<u64> = root["children"].as_array().unwrap().iter().map(|c| c.as_u64().unwrap()).collect();
    let meshes: Vec<u64> = children.iter().map(|&c| doc["nodes"][c as usize]["mesh"].as_u64().unwrap()).collect();
    assert_eq!(meshes, (0..scene.parts.len() as u64).collect::<Vec<_>>());
}

/// A closed surface with outward windings: its signed volume by the divergence theorem,
/// and the number of edges not met once each way (0 when closed and consistently wound).
/// Corners are compared on a 1 nm grid.
fn closed_volume(triangles: &[[nalgebra::Point3<f64>; 3]]) -> (f64, usize) {
    let key = |p: &nalgebra::Point3<f64>| [p.x, p.y, p.z].map(|x| (x * 1e9).round() as i64);
    let mut edges: std::collections::HashMap<([i64; 3], [i64; 3]), i64> = Default::default();
    let mut volume = 0.0;
    for t in triangles {
        volume += t[0].coords.dot(&t[1].coords.cross(&t[2].coords)) / 6.0;
        for i in 0..3 {
            let (a, b) = (key(&t[i]), key(&t[(i + 1) % 3]));
            if a < b {
                *edges.entry((a, b)).or_default() += 1;
            } else if b < a {
                *edges.entry((b, a)).or_default() -= 1;
            }
        }
    }
    (volume, edges.values().filter(|&&c| c != 0).count())
}

/// The drawn shapes are closed, wound outward, and of the volume of their polyhedra:
/// exact for the box, the 24-sided cylinder, the friction cone and a scaled mesh, and
/// just below the true volume for the inscribed sphere and capsule. Also: the scaled
/// mesh's bounds, no degenerate cap triangles on the cylinder, and `perpendicular`
/// unit and orthogonal to the axes and other directions.
#[test]
fn drawn_shapes_are_closed_outward_and_of_their_volume() {
    use hand_kinematics::Geometry;
    use std::f64::consts::PI;
    let polygon = |r: f64, n: f64| 0.5 * n * r * r * (2.0 * PI / n).sin();
    let (r, l) = (0.01, 0.04);
    let exact = [
        (Geometry::Box { size: [0.02, 0.03, 0.05] }, 0.02 * 0.03 * 0.05),
        (Geometry::Cylinder { radius: r, length: l }, polygon(r, 24.0) * l),
    ];
    for (g, expected) in exact {
        let (v, open) = closed_volume(&render::geometry_triangles(&g).unwrap());
        assert_eq!(open, 0, "{g:?}");
        assert!((v / expected - 1.0).abs() < 1e-12, "{g:?}: {v} against {expected}");
    }
    let sphere = 4.0 / 3.0 * PI * r.powi(3);
    let inscribed = [
        (Geometry::Sphere { radius: r }, sphere),
        (Geometry::Capsule { radius: r, length: l }, sphere + PI * r * r * l),
    ];
    for (g, smooth) in inscribed {
        let (v, open) = closed_volume(&render::geometry_triangles(&g).unwrap());
        assert_eq!(open, 0, "{g:?}");
        assert!(v < smooth && v > 0.97 * smooth, "{g:?}: {v} against {smooth}");
    }
    // A friction cone: apex at the contact, opening along the axis, base radius h·tan(half).
    let (apex, axis, h, half) =
        (nalgebra::Point3::new(0.1, -0.2, 0.3), nalgebra::Vector3::new(1.0, 2.0, -2.0), 0.03, 0.4);
    let cone = render::cone(apex, axis, h, half, 24);
    let (v, open) = closed_volume(&cone);
    assert_eq!(open, 0);
    let expected = polygon(h * half.tan(), 24.0) * h / 3.0;
    assert!((v / expected - 1.0).abs() < 1e-9, "cone: {v} against {expected}");
    let a = axis.normalize();
    for p in cone.iter().flatten() {
        let along = (p - apex).dot(&a);
        let across = ((p - apex) - a * along).norm();
        assert!(along.abs() < 1e-15 || (along - h).abs() < 1e-15, "{p:?} is {along} m along the axis");
        assert!(across <= h * half.tan() * (1.0 + 1e-12) && (along > 0.0 || across < 1e-15), "{p:?}");
    }
    // A mesh, scaled per axis: the object's own volume times the scales' product.
    let path = root().join("objects/cube.obj");
    let mesh = object::Mesh::load(&path, Default::default()).unwrap();
    let (unit, open) = closed_volume(&(0..mesh.triangles().len()).map(|t| mesh.corners(t)).collect::<Vec<_>>());
    assert!(open == 0 && unit > 0.0, "{unit}, {open} open edges");
    let scale = [2.0, 3.0, 0.5];
    let scaled = render::geometry_triangles(&Geometry::Mesh { path, scale }).unwrap();
    let (v, open) = closed_volume(&scaled);
    assert!(open == 0 && (v / (3.0 * unit) - 1.0).abs() < 1e-12, "{v} against 3 × {unit}, {open} open edges");
    // Scaled about the mesh's own origin: the 60 mm cube on z = 0 spans ±30 mm and 0 to 60 mm.
    let scene = render::Scene {
        parts: vec![render::Part { name: "mesh".into(), color: [0.5; 3], triangles: scaled, overlay: false }],
    };
    let (lo, hi) = scene.bounds();
    for k in 0..3 {
        let (l, h) = if k < 2 { (-0.03, 0.03) } else { (0.0, 0.06) };
        assert!((lo[k] - l * scale[k]).abs() < 1e-12 && (hi[k] - h * scale[k]).abs() < 1e-12, "axis {k}: {lo} {hi}");
    }
    // No degenerate triangles where a profile meets the axis: the cylinder is its 24
    // bottom and 24 top triangles and 48 on its side.
    let cylinder = render::geometry_triangles(&Geometry::Cylinder { radius: r, length: l }).unwrap();
    assert_eq!(cylinder.len(), 96);
    assert!(cylinder.iter().all(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() > 1e-9));
    // The unit vector perpendicular to an axis, for the three axes and others.
    let mut axes =
        vec![nalgebra::Vector3::x(), nalgebra::Vector3::y(), nalgebra::Vector3::z(), -nalgebra::Vector3::x()];
    axes.extend((0..20).map(|i| {
        let t = i as f64 * 0.7;
        nalgebra::Vector3::new(t.cos(), (1.3 * t).sin(), (0.4 * t).cos()).normalize()
    }));
    for a in axes {
        let u = render::perpendicular(&a);
        assert!((u.norm() - 1.0).abs() < 1e-12 && u.dot(&a).abs() < 1e-12, "{a:?}: {u:?}");
    }
}

/// The table: a square at its height, a fifth of the scene's larger horizontal extent
/// beyond it on every side, drawn from both faces.
#[test]
fn the_table_spans_the_scene_with_a_margin_and_has_two_faces() {
    // The scene spans 0.05 m one way and 0.1 m the other, along y and then along x: the
    // margin is 0.02 m either way.
    for swap in [false, true] {
        let corner =
            |x: f64, y: f64, z: f64| if swap { nalgebra::Point3::new(y, x, z) } else { nalgebra::Point3::new(x, y, z) };
        let tri = [corner(-0.01, 0.02, 0.05), corner(0.04, 0.02, 0.1), corner(-0.01, 0.12, 0.07)];
        let mut scene = render::Scene {
            parts: vec![render::Part { name: "object".into(), color: [0.5; 3], triangles: vec![tri], overlay: false }],
        };
        scene.add_table(-0.02);
        let table = scene.parts.last().unwrap();
        assert_eq!((table.name.as_str(), table.overlay, table.triangles.len()), ("table", false, 4));
        let (lo, hi) = scene.bounds();
        let (lo_expected, hi_expected) = (corner(-0.03, 0.0, -0.02), corner(0.06, 0.14, 0.1));
        assert!((lo - lo_expected).norm() < 1e-15 && (hi - hi_expected).norm() < 1e-15, "{lo} {hi}");
        assert!(table.triangles.iter().flatten().all(|p| p.z == -0.02));
        let up = table.triangles.iter().filter(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).z > 0.0).count();
        let area: f64 = table.triangles.iter().map(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0).sum();
        assert_eq!(up, 2, "two triangles face up, two down");
        assert!((area - 2.0 * 0.09 * 0.14).abs() < 1e-15, "{area}");
    }
}

/// A PNG is the rendered image, read back by the png crate; a zero size is a typed error.
#[test]
fn a_png_holds_the_render_and_a_zero_size_is_refused() {
    let tri = [
        nalgebra::Point3::new(0.0, 0.0, 0.0),
        nalgebra::Point3::new(0.1, 0.0, 0.0),
        nalgebra::Point3::new(0.0, 0.1, 0.1),
    ];
    let scene = render::Scene {
        parts: vec![render::Part {
            name: "object".into(),
            color: [0.2, 0.4, 0.8],
            triangles: vec![tri],
            overlay: false,
        }],
    };
    let path = std::env::temp_dir().join(format!("planner-render-{}.png", std::process::id()));
    for (w, h) in [(0, 10), (10, 0), (0, 0)] {
        let e = scene.write_png(&path, w, h).unwrap_err().to_string();
        assert!(e.contains(&format!("{w}×{h}")), "{e}");
    }
    scene.write_png(&path, 40, 30).unwrap();
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut data = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut data).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!((info.width, info.height, info.color_type), (40, 30, png::ColorType::Rgb));
    let image = scene.render(40, 30);
    assert_eq!(&data[..info.buffer_size()], &image[..]);
    assert!(image.chunks(3).any(|p| p != [255, 255, 255]), "the triangle is drawn");
}

/// The box `[lo, hi]` as the renderer draws a box shape (counter-clockwise from outside,
/// as `drawn_shapes_are_closed_outward_and_of_their_volume` checks), or clockwise when
/// `inward`.
fn cuboid(lo: [f64; 3], hi: [f64; 3], inward: bool) -> Vec<[nalgebra::Point3<f64>; 3]> {
    let size = [0, 1, 2].map(|k| hi[k] - lo[k]);
    let centre = nalgebra::Vector3::from([0, 1, 2].map(|k| (lo[k] + hi[k]) / 2.0));
    render::geometry_triangles(&hand_kinematics::Geometry::Box { size })
        .unwrap()
        .into_iter()
        .map(|t| t.map(|p| p + centre))
        .map(|t| if inward { [t[0], t[2], t[1]] } else { t })
        .collect()
}

/// The rasteriser against a ray caster written here. The scene has a box partly hidden
/// by a smaller one wound inward, two overlays inside the box (hidden from it in depth,
/// one in front of the other), a triangle of zero area and a plate facing away from the
/// light. In three image sizes every pixel must be the colour of the nearest surface hit
/// by the rays through its 2×2 samples, overlays first. The shading (ambient 0.35, the
/// light's Lambert term clamped at 0) and the sRGB transfer are restated here, not
/// derived. Every part but the degenerate one is seen, and every corner of the scene is
/// in view.
#[test]
fn the_render_is_the_ray_cast_of_its_scene() {
    use nalgebra::{Point3, Vector3};
    let part =
        |name: &str, color: [f64; 3], triangles, overlay| render::Part { name: name.into(), color, triangles, overlay };
    let mut parts = vec![
        part("box", [0.8, 0.3, 0.2], cuboid([0.0; 3], [0.1; 3], false), false),
        // In front of the box, seen from the camera's side, wound inward; its blue, shaded,
        // straddles the end of sRGB's linear segment (0.0031308).
        part("front", [0.2, 0.7, 0.004], cuboid([0.1, 0.05, 0.0], [0.14, 0.09, 0.05], true), false),
        // Inside the box, so hidden by it in depth; the first overlaps the second.
        part(
            "near overlay",
            [0.1, 0.2, 0.9],
            render::cone(Point3::new(0.07, 0.06, 0.05), Vector3::x(), 0.02, 0.5, 12),
            true,
        ),
        part("far overlay", [0.9, 0.8, 0.1], cuboid([0.02, 0.02, 0.03], [0.06, 0.08, 0.07], false), true),
    ];
    // The boxes are closed, outward or inward as asked.
    for (inward, volume) in [(false, 1e-3), (true, -1e-3)] {
        let (v, open) = closed_volume(&cuboid([0.0; 3], [0.1; 3], inward));
        assert!(open == 0 && (v - volume).abs() < 1e-15, "{v}, {open} open edges");
    }
    let degenerate = [Point3::new(0.0, 0.0, 0.1), Point3::new(0.05, 0.05, 0.1), Point3::new(0.1, 0.1, 0.1)];
    parts.push(part("degenerate", [0.0; 3], vec![degenerate], true));
    // The camera of `Scene::render`: 35° azimuth, 25° elevation, a 35° field of view
    // holding the bounding sphere, 2×2 samples per pixel.
    let (az, el, fov) = (35f64.to_radians(), 25f64.to_radians(), 35f64.to_radians());
    let dir = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
    let forward = -dir;
    let right = forward.cross(&Vector3::z()).normalize();
    let up = right.cross(&forward);
    let light = (dir + up * 0.5 + right * 0.3).normalize();
    // A plate turned a little toward the camera and away from the light: shaded 0.35.
    let n = (dir * 0.2 - up - right * 0.6).normalize();
    assert!(n.dot(&light) < -0.1);
    let (a, b) = (n.cross(&Vector3::z()).normalize() * 0.015, n.cross(&n.cross(&Vector3::z())).normalize() * 0.015);
    let c = Point3::new(0.05, 0.12, 0.12);
    let plate = vec![[c - a - b, c + a - b, c + a + b], [c - a - b, c + a + b, c - a + b]];
    parts.push(part("plate", [0.6, 0.6, 0.9], plate, false));
    let scene = render::Scene { parts };
    let (lo, hi) = scene.bounds();
    for (width, height) in [(64, 48), (40, 60), (33, 33)] {
        let (w, h) = (2 * width, 2 * height);
        let center = nalgebra::center(&lo, &hi);
        let radius = (hi - lo).norm() / 2.0;
        let eye = center + dir * (radius / (fov / 2.0).sin());
        let focal = (w.min(h) as f64 / 2.0) / (fov / 2.0).tan();
        for i in 0..8 {
            let c = Point3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][i >> 2]);
            let d = c - eye;
            let (x, y) = (d.dot(&right) / d.dot(&forward) * focal, d.dot(&up) / d.dot(&forward) * focal);
            assert!(x.abs() < w as f64 / 2.0 && y.abs() < h as f64 / 2.0, "corner {c} out of view");
        }
        // The nearest hit along a ray (Möller–Trumbore), over overlays first.
        let cast = |ray: &Vector3<f64>| -> (Option<usize>, [f64; 3]) {
            for overlay in [true, false] {
                let mut best: Option<(f64, usize, [f64; 3])> = None;
                for (i, p) in scene.parts.iter().enumerate().filter(|(_, p)| p.overlay == overlay) {
                    for t in &p.triangles {
                        let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
                        let q = ray.cross(&e2);
                        let det = e1.dot(&q);
                        if det.abs() < 1e-15 {
                            continue;
                        }
                        let s = eye - t[0];
                        let (u, v) = (s.dot(&q) / det, ray.dot(&s.cross(&e1)) / det);
                        let depth = e2.dot(&s.cross(&e1)) / det;
                        if u < 0.0 || v < 0.0 || u + v > 1.0 || depth <= 0.0 || best.is_some_and(|b| b.0 <= depth) {
                            continue;
                        }
                        let n = e1.cross(&e2).normalize();
                        let n = if n.dot(ray) > 0.0 { -n } else { n };
                        best = Some((depth, i, p.color.map(|c| c * (0.35 + 0.65 * n.dot(&light).max(0.0)))));
                    }
                }
                if let Some((_, i, color)) = best {
                    return (Some(i), color);
                }
            }
            (None, [1.0; 3])
        };
        let srgb = |v: f64| {
            let s = if v <= 0.0031308 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
            (s * 255.0).round() as u8
        };
        let image = scene.render(width, height);
        let mut wrong = Vec::new();
        let mut colours = std::collections::BTreeSet::new();
        let mut hits = vec![0; scene.parts.len() + 1];
        for y in 0..height {
            for x in 0..width {
                let mut sum = [0.0; 3];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (px, py) = ((2 * x + dx) as f64 + 0.5, (2 * y + dy) as f64 + 0.5);
                    let ray = forward + right * ((px - w as f64 / 2.0) / focal) - up * ((py - h as f64 / 2.0) / focal);
                    let (part, c) = cast(&ray);
                    hits[part.unwrap_or(scene.parts.len())] += 1;
                    (0..3).for_each(|i| sum[i] += c[i] / 4.0);
                }
                let expected = sum.map(srgb);
                let k = 3 * (y * width + x);
                if image[k..k + 3] != expected {
                    wrong.push((x, y, expected, [image[k], image[k + 1], image[k + 2]]));
                }
                colours.insert(expected);
            }
        }
        assert!(
            wrong.is_empty(),
            "{width}×{height}: {} pixels differ, first {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(3)]
        );
        assert!(colours.len() > 12, "{width}×{height}: only {} colours", colours.len());
        // Every part is seen but the degenerate one, and so is the background.
        assert!(hits[..4].iter().chain(&hits[5..]).all(|&n| n > 20) && hits[4] == 0, "{width}×{height}: {hits:?}");
    }
}

fn sphere_grasp(points: &[(f64, f64)]) -> Grasp {
    Grasp::new(
        points
            .iter()
            .map(|&(t, p)| {
                let n = [p.sin() * t.cos(), p.sin() * t.sin(), p.cos()];
                Contact::new([0.05 * n[0], 0.05 * n[1], 0.05 * n[2]], n).unwrap()
            })
            .collect(),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The heuristic is necessary: whatever it rejects, the exact test proves is not
    /// force closure.
    #[test]
    fn the_cone_heuristic_never_rejects_a_force_closure_grasp(
        points in proptest::collection::vec((0.0..std::f64::consts::TAU, 0.0..std::f64::consts::PI), 2..6),
        mu in 0.1f64..1.0,
    ) {
        let g = sphere_grasp(&points);
        let friction = Friction::new(mu).unwrap();
        let heuristic = ConeHeuristic { friction };
        if heuristic.test(&g).is_err() {
            let exact = wrench::SphereEvaluator::new(friction, TorqueReference::new([0.0; 3], 0.05).unwrap(), wrench::Method::Exact)
                .unwrap()
                .with_config(wrench::QualityConfig { goal: wrench::Goal::ForceClosure, ..Default::default() });
            prop_assert!(!exact.quality(&g).quality.is_force_closure());
        }
    }
}

#[test]
fn closing_directions_flex_the_fingers_and_leave_abduction_free() {
    // The DLR Hand II: per finger an abduction joint (no closing side) and flexion joints
    // that close toward the other fingertips; closing them brings the fingertip nearer
    // the fingertips' centroid in the opposing postures.
    use crate::stages::{closing_directions, finger_chains, opposition_postures};
    let hand = hand_kinematics::Hand::load(root().join("hands/dlr_hand_ii")).unwrap();
    let chains = finger_chains(&hand);
    let thumb = hand.fingers.iter().position(|f| f.spec.thumb).unwrap();
    let postures = opposition_postures(&hand, thumb);
    let closing = closing_directions(&hand, thumb, &chains, &postures);
    for (f, (chain, signs)) in chains.iter().zip(&closing).enumerate() {
        let names: Vec<(&str, i8)> = chain
            .iter()
            .zip(signs)
            .map(|(&d, &s)| (hand.model.joints()[hand.model.dofs()[d]].name.as_str(), s))
            .collect();
        for (name, sign) in &names {
            if name.ends_with("flexion") || name.ends_with("medial") {
                assert_eq!(*sign, 1, "{}: {names:?}", hand.fingers[f].spec.name);
            }
        }
    }
    // The other bundled hands, and a hand reduced to one finger: no closing side.
    for name in ["barrett_bh8_like", "parallel_jaw"] {
        let hand = hand_kinematics::Hand::load(root().join("hands").join(name)).unwrap();
        let chains = finger_chains(&hand);
        let closing = closing_directions(&hand, 0, &chains, &[]);
        assert_eq!(closing.iter().map(Vec::len).collect::<Vec<_>>(), chains.iter().map(Vec::len).collect::<Vec<_>>());
    }
    let mut one = hand.clone();
    one.fingers.truncate(1);
    let chains = finger_chains(&one);
    assert!(closing_directions(&one, 0, &chains, &[]).iter().flatten().all(|&s| s == 0));
}

/// A generator that panics on one candidate and rejects every other after 0.1 ms,
/// counting the candidates it was asked for.
struct PanicsOnThree(std::sync::atomic::AtomicU64);

impl grasp::ContactGenerator for PanicsOnThree {
    fn generate(&self, seed: u64) -> Result<grasp::Candidate, String> {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if seed == crate::pipeline::candidate_seed(1, 3) {
            panic!("stage failure on candidate 3");
        }
        std::thread::sleep(std::time::Duration::from_micros(100));
        Err("nothing here".into())
    }
}

#[test]
fn a_panicking_stage_stops_the_run_at_once() {
    // The panic reaches the caller once the panic hook has run (printing a backtrace can
    // take a second), not after the budget of 10⁶ candidates (50 s of sleeping).
    let s = setup("bottle");
    let mut stages = s.stages().unwrap();
    let counter = std::sync::Arc::new(PanicsOnThree(std::sync::atomic::AtomicU64::new(0)));
    struct Shared(std::sync::Arc<PanicsOnThree>);
    impl grasp::ContactGenerator for Shared {
        fn generate(&self, seed: u64) -> Result<grasp::Candidate, String> {
            self.0.generate(seed)
        }
    }
    stages.generator = Box::new(Shared(counter.clone()));
    let planner = Planner::new(stages);
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| planner.plan(&config(1, 1_000_000, 2))));
    assert!(run.is_err(), "the panic must reach the caller");
    let asked = counter.0.load(std::sync::atomic::Ordering::Relaxed);
    assert!(asked < 200_000, "{asked} candidates drawn before the panic surfaced");
}

/// Every bundled hand with every bundled object is of a size the planner can work with,
/// and no warning is given; the same meshes read in the wrong unit get one that names
/// `--scale`.
#[test]
fn an_object_in_the_wrong_unit_is_warned_about() {
    let root = root();
    let mut objects: Vec<PathBuf> = std::fs::read_dir(root.join("objects"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    objects.sort();
    assert!(objects.len() >= 9);
    for hand in ["dlr_hand_ii", "barrett_bh8_like", "parallel_jaw"] {
        let hand = load_hand(&root.join("hands").join(hand)).unwrap();
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        let span = hand.span(&mut rng, hand_kinematics::SPAN_SAMPLES);
        assert!(span > 0.05 && span < 1.0, "{}: span {span}", hand.name);
        for o in &objects {
            let (mesh, _) = load_object(o, 1.0).unwrap();
            let (lo, hi) = mesh.bounding_box();
            let sides = hi - lo;
            assert_eq!(size_warning(&sides, span, 1.0), None, "{} with {}", hand.name, o.display());
            let mm = size_warning(&(sides * 1000.0), span, 1.0).unwrap_or_else(|| panic!("{}", o.display()));
            assert!(mm.contains("--scale (0.001 for mm)"), "{mm}");
            let tiny = size_warning(&(sides * 1e-4), span, 1e-4).unwrap_or_else(|| panic!("{}", o.display()));
            assert!(tiny.contains("drop --scale") && tiny.contains("e-"), "{tiny}");
        }
    }
    // The thresholds themselves: at 0.25 m of span (a power of 2, so that the limits are
    // exact), 3 spans is 0.75 m and 1 % is 2.5 mm; each limit is not yet a warning.
    let v = nalgebra::Vector3::new;
    assert!(size_warning(&v(0.76, 1.0, 1.0), 0.25, 1.0).is_some());
    assert_eq!(size_warning(&v(0.75, 1.0, 1.0), 0.25, 1.0), None);
    assert!(size_warning(&v(0.0024, 0.001, 0.001), 0.25, 1.0).is_some());
    assert_eq!(size_warning(&v(0.0025, 0.001, 0.001), 0.25, 1.0), None);
    // Sides of 1 cm and more in fixed point, smaller ones in scientific notation.
    let w = size_warning(&v(0.01, 0.005, 0.001), 2.0, 1.0).unwrap();
    assert!(w.starts_with("the object is 0.010 × 5.000e-3 × 1.000e-3 m (at --scale 1)"), "{w}");
}

/// The Barrett-like hand (one joint per finger) on the cube: a pad can only face a flat
/// face where the hand's pose puts it, so the generator slides the hand until every pad
/// lies on the surface facing it within the IK's tolerance. Those candidates are IK
/// solutions as they stand, and the planner finds grasps; without the slide, the same
/// candidates go to the IK as placed.
#[test]
fn a_hand_with_one_joint_per_finger_slides_its_pads_onto_the_cube() {
    let s =
        Setup::load(&root().join("hands/barrett_bh8_like"), &root().join("objects/cube.obj"), SetupOptions::default())
            .unwrap();
    let stages = s.stages().unwrap();
    let tolerance = s.options.ik.normal_tolerance;
    let reach = s.options.ik.position_tolerance;
    let (mut candidates, mut exact) = (0, 0);
    for seed in 0..300 {
        let Ok(c) = stages.generator.generate(seed) else { continue };
        candidates += 1;
        let hint = c.hint.expect("the hand-driven generator gives its pose");
        let poses = s.hand.model.forward(&hint.joints).unwrap();
        let on = c.grasp.contacts().iter().zip(&hint.assignment).all(|(contact, &f)| {
            let (miss, angle) = s.hand.fingers[f].miss(&poses, &hint.object_from_palm, contact);
            miss <= reach && angle <= tolerance
        });
        if on {
            exact += 1;
            let ik = stages.ik.configure_near(&c.grasp, &hint);
            assert!(ik.is_ok(), "seed {seed}: an exact pose refused by the IK: {:?}", ik.err());
        }
    }
    println!("{exact} of {candidates} candidates with every pad on the cube within {reach} m and {tolerance} rad");
    assert!(exact >= 5, "{exact} of {candidates}");
    let plan = s.planner().unwrap().plan(&config(1, 5_000, 2)).unwrap();
    assert!(!plan.grasps.is_empty(), "{:?}", plan.diagnosis());
}

/// A hand whose fingertips are plain spheres (as a user writes for a URDF without
/// fingertip frames) gives the generator no pad direction to put on the thumb's contact.
/// The thumb then pushes toward the other fingertips, which reach round the object: the
/// DLR Hand II with sphere tips grasps the sphere within a few hundred candidates (with
/// the palm merely turned to the contact's normal, none of 264 candidates had every
/// fingertip on the surface).
#[test]
fn a_sphere_tipped_thumb_pushes_toward_the_other_fingers() {
    let dir = std::env::temp_dir().join(format!("planner-sphere-tips-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let dlr = root().join("hands/dlr_hand_ii");
    let toml = std::fs::read_to_string(dlr.join("hand.toml")).unwrap();
    let rounded = r#"tip = { kind = "rounded", center = [0, 0, -0.009], radius = 0.009, normal = [1, 0, 1], cone = 0.7853981634 }"#;
    assert_eq!(toml.matches(rounded).count(), 4, "the DLR sidecar's tips changed");
    let toml = toml.replace(rounded, r#"tip = { kind = "sphere", center = [0, 0, -0.009], radius = 0.009 }"#).replace(
        r#"urdf = "dlr_hand_ii.urdf""#,
        &format!("urdf = {:?}", dlr.join("dlr_hand_ii.urdf").display().to_string()),
    );
    std::fs::write(dir.join("hand.toml"), toml).unwrap();
    let s = Setup::load(&dir, &root().join("objects/sphere.obj"), SetupOptions::default()).unwrap();
    let plan = s.planner().unwrap().plan(&config(1, 300, 2)).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(!plan.grasps.is_empty(), "{:?}", plan.diagnosis());
}

/// On a table under the cube (`Table::Base`), no grasp touches the bottom face or comes
/// so close to the floor that a fingertip (radius 9 mm) would reach below it; the same
/// seeds without the table give a grasp on the bottom face.
#[test]
fn grasps_of_an_object_on_a_table_stay_above_it() {
    let lowest = |table| {
        let s = setup_with("cube", SetupOptions { table, ..SetupOptions::default() });
        let plan = s.planner().unwrap().plan(&config(10, 2_000, 2)).unwrap();
        assert_eq!(plan.grasps.len(), 10, "{:?}", plan.diagnosis());
        plan.grasps.iter().flat_map(|g| g.grasp.contacts().iter().map(|c| c.point().z)).fold(f64::INFINITY, f64::min)
    };
    let floating = lowest(Table::None);
    assert!(floating < 1e-9, "without a table a grasp uses the bottom face: lowest contact {floating} m");
    let standing = lowest(Table::Base);
    let (radius, tolerance) = (0.009, collision::CollisionConfig::default().penetration_tolerance);
    assert!(standing >= radius - tolerance, "lowest contact {standing} m");
}

/// Stage 4's rule at and around the threshold: a lower bound above it passes; an upper
/// bound at or below it is a rejection with a proof; bounds across it, and grasps not
/// proved force closure, are rejections without one.
#[test]
fn the_quality_stage_passes_only_a_lower_bound_above_the_threshold() {
    use crate::pipeline::passes;
    let fc = Quality::ForceClosure(grasp::Bounds { lower: 0.2, upper: 0.3 });
    for t in [0.0, 0.1999] {
        assert_eq!(passes(&fc, t), Ok(()), "threshold {t}");
    }
    for t in [0.2, 0.25, 0.2999] {
        let e = passes(&fc, t).unwrap_err();
        assert!(e.contains("Q in [0.2000, 0.3000] not certified above"), "threshold {t}: {e}");
    }
    for t in [0.3, 0.5] {
        let e = passes(&fc, t).unwrap_err();
        assert!(e.starts_with("Q ≤ 0.3000 below the threshold"), "threshold {t}: {e}");
    }
    let witness = grasp::Witness { direction: nalgebra::Vector6::x(), support: 0.0 };
    let undecided = Quality::Undecided(grasp::Bounds { lower: 0.0, upper: 0.3 });
    for t in [0.0, -1.0] {
        assert!(passes(&Quality::NotForceClosure(witness), t).unwrap_err().contains("not force closure"));
        assert!(passes(&undecided, t).unwrap_err().contains("undecided"));
    }
}

/// A threshold above 0 (the human grasp's quality): every grasp the planner accepts is
/// certified above it by an independent evaluation, and the quality stage rejected
/// force-closure grasps for being below it.
#[test]
fn a_positive_threshold_is_certified_for_every_accepted_grasp() {
    let s = above_human("cylinder");
    assert!(s.min_quality > 0.0);
    let plan = s.planner().unwrap().plan(&config(6, 3000, 0)).unwrap();
    assert!(!plan.grasps.is_empty(), "{:?}", plan.diagnosis());
    for g in &plan.grasps {
        assert!(g.quality.lower > s.min_quality, "{:?} against {}", g.quality, s.min_quality);
        recheck(&s, g);
    }
    let below = plan.rejected.iter().filter(|r| r.stage == Stage::Quality && r.reason.contains("threshold")).count();
    assert!(below > 0, "no candidate was rejected for its quality: {:?}", plan.stages);
}

/// The rejection rate, and the diagnosis of a plan without grasps: the pipeline stage
/// that rejected most (the measure's counters are not a stage), then the last stage that
/// passed nothing, each with an example, and neither when nothing was rejected.
#[test]
fn the_diagnosis_names_the_stage_that_rejected_most_and_the_one_nothing_passed() {
    let stage = |name: &str, tried: u64, passed: u64| StageStats {
        name: name.into(),
        tried,
        passed,
        seconds: 0.0,
        examples: vec![format!("{name} said no")],
    };
    assert_eq!(stage("a", 40, 10).rejection_rate(), 0.75);
    assert_eq!(stage("a", 40, 40).rejection_rate(), 0.0);
    assert_eq!(stage("a", 0, 0).rejection_rate(), 0.0);
    let mut plan = Plan {
        grasps: Vec::new(),
        stages: vec![
            stage("contacts", 100, 70),
            stage("constraints", 70, 40),
            stage("force_closure", 40, 10),
            stage("quality", 10, 0),
            stage("edges", 0, 0),
            stage("ik", 0, 0),
            stage("collision", 0, 0),
            stage("measure", 1000, 0),
        ],
        candidates: 100,
        elapsed: Duration::from_millis(1500),
        time_to_first: None,
        time_to_each: Vec::new(),
        stop: StopReason::Candidates,
        rejected: Vec::new(),
    };
    let head = "no grasp in 100 candidates (1.50 s, stopped on candidates)";
    assert_eq!(
        plan.diagnosis().unwrap(),
        format!(
            "{head}; stage force_closure rejected 30 of 40, e.g. \"force_closure said no\"; \
             nothing passed stage quality, e.g. \"quality said no\""
        )
    );
    // A later stage with fewer rejections but more candidates is not the worst.
    let mut other = plan.clone();
    other.stages[..4].clone_from_slice(&[
        stage("contacts", 100, 40),
        stage("constraints", 40, 30),
        stage("force_closure", 30, 10),
        stage("quality", 10, 0),
    ]);
    assert_eq!(
        other.diagnosis().unwrap(),
        format!(
            "{head}; stage contacts rejected 60 of 100, e.g. \"contacts said no\"; \
             nothing passed stage quality, e.g. \"quality said no\""
        )
    );
    // The stage that passed nothing also rejected most: it is named once.
    plan.stages[3] = stage("quality", 50, 0);
    assert_eq!(plan.diagnosis().unwrap(), format!("{head}; stage quality rejected 50 of 50, e.g. \"quality said no\""));
    // Nothing was tried: no stage to blame.
    for s in &mut plan.stages[..STAGE_NAMES.len()] {
        *s = stage(&s.name.clone(), 0, 0);
    }
    plan.candidates = 0;
    plan.stop = StopReason::TimeLimit;
    assert_eq!(plan.diagnosis().unwrap(), "no grasp in 0 candidates (1.50 s, stopped on time_limit)");
}

/// Stage 2 refuses a pair of contacts closer or farther apart than the hand allows,
/// naming the pair, and keeps both limits.
#[test]
fn the_gripper_constraints_refuse_pairs_outside_the_span_and_keep_its_ends() {
    use crate::stages::GripperConstraints;
    let k = GripperConstraints {
        constraints: hand_kinematics::Constraints { min_contact_distance: 0.02, max_contact_distance: 0.1 },
    };
    let at = |xs: &[f64]| {
        Grasp::new(xs.iter().map(|&x| Contact::new([x, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap()).collect()).unwrap()
    };
    for xs in [&[0.0, 0.02][..], &[0.0, 0.1], &[0.0, 0.05, 0.1]] {
        assert_eq!(k.test(&at(xs)), Ok(()), "{xs:?}");
    }
    let e = k.test(&at(&[0.0, 0.01])).unwrap_err();
    assert_eq!(e, "contacts 0 and 1 are 10.0 mm apart; the hand allows 20.0–100.0 mm");
    let e = k.test(&at(&[0.0, 0.05, 0.16])).unwrap_err();
    assert!(e.starts_with("contacts 0 and 2 are 160.0 mm apart"), "{e}");
    let e = k.test(&at(&[0.0, 0.05, 0.06])).unwrap_err();
    assert!(e.starts_with("contacts 1 and 2 are 10.0 mm apart"), "{e}");
}

/// Stage 5 refuses a contact nearer a sharp edge than its minimum, naming it, and keeps
/// a contact at exactly the minimum.
#[test]
fn the_edge_check_refuses_contacts_near_an_edge_and_keeps_the_minimum() {
    use crate::stages::EdgeCheck;
    let (mesh, _) = load_object(&root().join("objects/cube.obj"), 1.0).unwrap();
    let edges = std::sync::Arc::new(object::SharpEdges::new(&mesh, object::DEFAULT_SHARP_ANGLE));
    let top = |x: f64| Contact::new([x, 0.0, 0.06], [0.0, 0.0, 1.0]).unwrap();
    let check = EdgeCheck { edges: edges.clone(), min_distance: 0.005 };
    // The top face's centre is 30 mm from its four edges.
    assert!((edges.distance(&top(0.0).point()) - 0.03).abs() < 1e-12);
    assert_eq!(check.test(&Grasp::new(vec![top(0.0), top(-0.01)]).unwrap()), Ok(()));
    let e = check.test(&Grasp::new(vec![top(0.0), top(0.027)]).unwrap()).unwrap_err();
    assert_eq!(e, "contact 1 is 3.0 mm from a sharp edge; the minimum is 5.0 mm");
    let d = edges.distance(&top(0.025).point());
    let exact = EdgeCheck { edges, min_distance: d };
    assert_eq!(exact.test(&Grasp::new(vec![top(0.025)]).unwrap()), Ok(()));
}

/// Candidate seeds: for run seed 0, the SplitMix64 stream (its published first outputs);
/// for any seed, distinct over many candidates and seeds.
#[test]
fn candidate_seeds_are_splitmix64_and_distinct() {
    let reference = [0xe220_a839_7b1d_cdaf, 0x6e78_9e6a_a1b9_65f4, 0x06c4_5d18_8009_454f, 0xf88b_b8a8_724c_81ec];
    for (i, &r) in reference.iter().enumerate() {
        assert_eq!(candidate_seed(0, i as u64), r, "index {i}");
    }
    let mut seen = std::collections::HashSet::new();
    for seed in [1, 2, 3, u64::MAX] {
        for i in 0..10_000 {
            assert!(seen.insert(candidate_seed(seed, i)), "seed {seed}, index {i} repeats");
        }
    }
}

/// The heuristic's directions include each pair's bisector: here two contacts share a
/// normal tilted 55° one way and a third is tilted 55° the other way, so that neither
/// the normals' mean (pulled toward the pair) nor any normal is within 90° − atan μ of
/// all three, but the bisector of the two tilts, the z axis, is (cos 55° ≥ sin(atan ½)).
#[test]
fn the_cone_heuristic_finds_a_direction_only_a_bisector_proves() {
    let friction = Friction::new(0.5).unwrap();
    let a = 55f64.to_radians();
    let (up, down) = ([0.0, a.sin(), a.cos()], [0.0, -a.sin(), a.cos()]);
    let g = Grasp::new(vec![
        Contact::new([0.0, 0.03, 0.0], up).unwrap(),
        Contact::new([0.02, 0.03, 0.0], up).unwrap(),
        Contact::new([0.0, -0.03, 0.0], down).unwrap(),
    ])
    .unwrap();
    let e = ConeHeuristic { friction }.test(&g).unwrap_err();
    assert!(e.contains("within 63.4° of [0.00, 0.00, 1.00]"), "{e}");
    let exact =
        wrench::SphereEvaluator::new(friction, TorqueReference::new([0.0; 3], 0.05).unwrap(), wrench::Method::Exact)
            .unwrap();
    assert!(matches!(exact.quality(&g).quality, Quality::NotForceClosure(_)));
}

/// The hands' anatomy, against their URDFs: which links lead to one finger's tip only
/// (the rest are the palm), and which independent joints move one finger only (a joint
/// two fingers share, such as the Barrett spread or the jaw's mimicked slide, is
/// nobody's).
#[test]
fn each_finger_owns_its_links_and_joints() {
    use crate::stages::{finger_chains, link_owners};
    type Expected<'a> = (&'a str, &'a [(&'a str, &'a [&'a str], &'a [&'a str])], &'a [&'a str]);
    let hands: [Expected; 3] = [
        (
            "dlr_hand_ii",
            &[
                (
                    "thumb",
                    &[
                        "thumb_base",
                        "thumb_knuckle",
                        "thumb_proximal",
                        "thumb_middle",
                        "thumb_distal_link",
                        "thumb_tip",
                    ],
                    &["thumb_palm", "thumb_abduction", "thumb_flexion", "thumb_medial"],
                ),
                (
                    "index",
                    &["index_knuckle", "index_proximal", "index_middle", "index_distal_link", "index_tip"],
                    &["index_abduction", "index_flexion", "index_medial"],
                ),
                (
                    "middle",
                    &["middle_knuckle", "middle_proximal", "middle_middle", "middle_distal_link", "middle_tip"],
                    &["middle_abduction", "middle_flexion", "middle_medial"],
                ),
                (
                    "ring",
                    &["ring_knuckle", "ring_proximal", "ring_middle", "ring_distal_link", "ring_tip"],
                    &["ring_abduction", "ring_flexion", "ring_medial"],
                ),
            ],
            &["palm"],
        ),
        (
            "barrett_bh8_like",
            &[
                ("thumb", &["f3_base", "f3_link1", "f3_link2", "f3_tip"], &["f3_proximal"]),
                ("finger1", &["f1_base", "f1_link1", "f1_link2", "f1_tip"], &["f1_proximal"]),
                ("finger2", &["f2_base", "f2_link1", "f2_link2", "f2_tip"], &["f2_proximal"]),
            ],
            &["palm"],
        ),
        (
            "parallel_jaw",
            &[("left", &["left_finger", "left_pad"], &[]), ("right", &["right_finger", "right_pad"], &[])],
            &["base"],
        ),
    ];
    for (name, fingers, palm_links) in hands {
        let hand = hand_kinematics::Hand::load(root().join("hands").join(name)).unwrap();
        let links = |owned: &[bool]| -> Vec<String> {
            let mut v: Vec<String> =
                hand.model.links().iter().zip(owned).filter(|(_, o)| **o).map(|(l, _)| l.name.clone()).collect();
            v.sort();
            v
        };
        let sorted = |names: &[&str]| {
            let mut v: Vec<String> = names.iter().map(|s| s.to_string()).collect();
            v.sort();
            v
        };
        let (owned, palm) = link_owners(&hand);
        let chains = finger_chains(&hand);
        assert_eq!(hand.fingers.len(), fingers.len(), "{name}");
        assert_eq!(links(&palm), sorted(palm_links), "{name}");
        for (f, (finger, own_links, own_joints)) in fingers.iter().enumerate() {
            assert_eq!(hand.fingers[f].spec.name, *finger, "{name}");
            assert_eq!(links(&owned[f]), sorted(own_links), "{name} {finger}");
            let joints: Vec<&str> =
                chains[f].iter().map(|&d| hand.model.joints()[hand.model.dofs()[d]].name.as_str()).collect();
            assert_eq!(joints, *own_joints, "{name} {finger}");
        }
    }
}

/// The closing directions against finite differences of the forward kinematics (not
/// the Jacobian the code uses): over the same postures, a joint's mean fingertip motion
/// toward its target (the thumb's tip, or for the thumb the other tips' centroid),
/// against its mean motion, gives its sign by the `CLOSING_BIAS` rule. Checked on
/// the DLR Hand II, on it reduced to the thumb and the index finger (two fingers still
/// close), and on the Barrett-like hand; and the opposing postures face the other tips.
#[test]
fn closing_directions_agree_with_finite_differences() {
    use crate::stages::{CLOSING_BIAS, CLOSING_SAMPLES, OPPOSITION_ANGLE, closing_directions, finger_chains};
    use crate::stages::{POSTURES, opposition_postures};
    let dlr = hand_kinematics::Hand::load(root().join("hands/dlr_hand_ii")).unwrap();
    let mut two = dlr.clone();
    two.fingers.truncate(2);
    assert!(two.fingers[0].spec.thumb && !two.fingers[1].spec.thumb);
    let barrett = hand_kinematics::Hand::load(root().join("hands/barrett_bh8_like")).unwrap();
    // The DLR Hand II with the index finger's flexion axis and limits reversed: that
    // joint now closes as its value decreases.
    let dir = std::env::temp_dir().join(format!("planner-reversed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(root().join("hands/dlr_hand_ii/hand.toml"), dir.join("hand.toml")).unwrap();
    let urdf = std::fs::read_to_string(root().join("hands/dlr_hand_ii/dlr_hand_ii.urdf")).unwrap();
    let joint = "<joint name=\"index_flexion\" type=\"revolute\">";
    let (head, tail) = urdf.split_once(joint).unwrap();
    let tail = tail.replacen("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>", 1).replacen(
        "lower=\"0\" upper=\"1.57079633\"",
        "lower=\"-1.57079633\" upper=\"0\"",
        1,
    );
    std::fs::write(dir.join("dlr_hand_ii.urdf"), format!("{head}{joint}{tail}")).unwrap();
    let reversed = hand_kinematics::Hand::load(&dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let index = reversed.fingers.iter().position(|f| f.spec.name == "index").unwrap();
    let flexion = finger_chains(&reversed)[index]
        .iter()
        .position(|&d| reversed.model.joints()[reversed.model.dofs()[d]].name == "index_flexion")
        .unwrap();
    // Each hand, and a sign it must give whatever the finite differences say.
    for (label, hand, required) in [
        ("DLR", &dlr, None),
        ("DLR thumb and index", &two, None),
        ("Barrett", &barrett, None),
        ("DLR, index flexion reversed", &reversed, Some((index, flexion, -1))),
    ] {
        let thumb = hand.fingers.iter().position(|f| f.spec.thumb).unwrap();
        let chains = finger_chains(hand);
        let postures = opposition_postures(hand, thumb);
        assert!(!postures.is_empty() && postures.len() <= POSTURES, "{label}: {} postures", postures.len());
        let tips = |q: &[f64]| -> Vec<nalgebra::Point3<f64>> {
            let poses = hand.model.forward(q).unwrap();
            hand.fingers.iter().map(|f| f.tip_in_root(&poses)).collect()
        };
        let n = hand.fingers.len();
        let centroid = |t: &[nalgebra::Point3<f64>], f: usize| -> nalgebra::Vector3<f64> {
            (0..n).filter(|&g| g != f).map(|g| t[g].coords).sum::<nalgebra::Vector3<f64>>() / (n - 1) as f64
        };
        for q in &postures {
            let poses = hand.model.forward(q).unwrap();
            let t = tips(q);
            let finger = &hand.fingers[thumb];
            let facing = poses[finger.link].rotation * finger.direction().unwrap();
            let angle = facing.angle(&(centroid(&t, thumb) - t[thumb].coords));
            assert!(angle <= OPPOSITION_ANGLE + 1e-12, "{label}: the thumb is {angle} rad off");
        }
        let closing = closing_directions(hand, thumb, &chains, &postures);
        if let Some((f, c, sign)) = required {
            assert_eq!(closing[f][c], sign, "{label}: {closing:?}");
        }
        let h = 1e-6;
        let mut decided = 0;
        for (f, chain) in chains.iter().enumerate() {
            for (c, &d) in chain.iter().enumerate() {
                let (mut toward, mut magnitude) = (0.0, 0.0);
                for q in postures.iter().take(CLOSING_SAMPLES) {
                    let t = tips(q);
                    let target = if f == thumb { centroid(&t, f) } else { t[thumb].coords };
                    let inward = (target - t[f].coords).normalize();
                    let mut moved = q.clone();
                    moved[d] += h;
                    let v = (tips(&moved)[f] - t[f]) / h;
                    toward += v.dot(&inward);
                    magnitude += v.norm();
                }
                let share = toward / magnitude;
                if (share.abs() - CLOSING_BIAS).abs() < 1e-3 {
                    continue;
                }
                let expected = if share >= CLOSING_BIAS {
                    1
                } else if share <= -CLOSING_BIAS {
                    -1
                } else {
                    0
                };
                assert_eq!(closing[f][c], expected, "{label}: finger {f}, joint {d}, share {share}");
                decided += 1;
            }
        }
        assert!(decided > 0, "{label}");
    }
}
