use super::*;
use grasp::{Contact, Grasp, HandConfiguration};
use hand_kinematics::{Constraints, FingerSpec, HandModel, Sidecar, Tip};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::path::Path;

/// A one-link "hand": a root link carrying `geometry`, with its pad at the origin.
fn probe_hand(geometry: &str) -> Hand {
    let urdf = format!(
        r#"<robot name="probe"><link name="probe"><collision><geometry>{geometry}</geometry></collision></link></robot>"#
    );
    one_finger_hand(&urdf, "probe")
}

/// The hand of `urdf` with one finger, `tip_link`, whose pad is at the link's origin.
fn one_finger_hand(urdf: &str, tip_link: &str) -> Hand {
    let model = HandModel::from_urdf_str(urdf, Path::new(".")).unwrap();
    let sidecar = Sidecar {
        name: model.name().into(),
        urdf: "hand.urdf".into(),
        fingers: vec![FingerSpec {
            name: tip_link.into(),
            tip_link: tip_link.into(),
            tip: Tip::Pad { point: [0.0; 3], normal: [0.0, 0.0, 1.0], radius: 0.01 },
            thumb: false,
            max_force: 1.0,
        }],
        constraints: Constraints { min_contact_distance: 0.0, max_contact_distance: 1.0 },
        torsion: 0.0,
    };
    Hand::new(model, sidecar, ".".into()).unwrap()
}

fn at(translation: [f64; 3], rotation: UnitQuaternion<f64>) -> HandConfiguration {
    HandConfiguration {
        object_from_palm: Isometry3::from_parts(Translation3::from(Vector3::from(translation)), rotation),
        joints: vec![],
        assignment: vec![],
        position_residual: 0.0,
        normal_residual: 0.0,
    }
}

/// A grasp far from everything, so that no pad allowance applies.
fn far_grasp() -> Grasp {
    Grasp::new(vec![Contact::new([10.0, 10.0, 10.0], [0.0, 0.0, 1.0]).unwrap()]).unwrap()
}

fn cube_checker(geometry: &str) -> Checker {
    // The bundled cube: side 0.06 m, standing on z = 0, centred on the z axis.
    Checker::from_mesh(probe_hand(geometry), &object::primitives::cube().mesh).unwrap()
}

fn depth_of(checker: &Checker, config: &HandConfiguration) -> f64 {
    checker.report(&far_grasp(), config).unwrap()[0].depth
}

#[test]
fn sphere_against_a_box_at_a_known_depth() {
    let checker = cube_checker(r#"<sphere radius="0.01"/>"#);
    for sink in [0.001, 0.004, 0.009, 0.015] {
        // Centre above the top face (z = 0.06) so that the ball sinks by `sink`.
        let config = at([0.01, -0.02, 0.06 + 0.01 - sink], UnitQuaternion::identity());
        let depth = depth_of(&checker, &config);
        assert!((depth - sink).abs() < 1e-9, "sink {sink}: depth {depth}");
        let c = checker.check(&far_grasp(), &config).unwrap_err();
        assert_eq!(c.link, "probe");
        assert_eq!(c.kind, CollisionKind::Penetration);
    }
    // Clear by 1 mm.
    let config = at([0.0, 0.0, 0.071], UnitQuaternion::identity());
    assert!(checker.check(&far_grasp(), &config).is_ok());
    assert!(depth_of(&checker, &config) < 0.0);
}

#[test]
fn box_corner_into_a_box() {
    // A 2 cm cube turned 45° about x and y so that a corner points down into the +z face.
    let checker = cube_checker(r#"<box size="0.02 0.02 0.02"/>"#);
    let turn = UnitQuaternion::rotation_between(&Vector3::new(1.0, 1.0, 1.0), &-Vector3::z()).unwrap();
    let half_diagonal = 0.01 * 3f64.sqrt();
    let config = at([0.0, 0.0, 0.06 + half_diagonal - 0.002], turn);
    let depth = depth_of(&checker, &config);
    assert!((depth - 0.002).abs() < 1e-6, "depth {depth}");
    let clear = at([0.0, 0.0, 0.06 + half_diagonal + 0.001], turn);
    assert!(checker.check(&far_grasp(), &clear).is_ok());
}

#[test]
fn capsule_inside_a_closed_mesh_is_a_collision() {
    // Radius 9 mm, 20 mm between the sphere centres, at the centre of the 6 cm cube and of
    // the r = 4 cm sphere: no triangle is touched.
    for (mesh, centre) in [(object::primitives::cube().mesh, 0.03), (object::primitives::sphere().mesh, 0.04)] {
        let checker = Checker::from_mesh(probe_hand(r#"<capsule radius="0.009" length="0.02"/>"#), &mesh).unwrap();
        let config = at([0.0, 0.0, centre], UnitQuaternion::identity());
        let shape_pose = pose(&config.object_from_palm);
        let trimesh = checker.object().trimesh();
        let capsule = Capsule::new_z(0.01, 0.009);
        let parry_says = query::intersection_test(&Pose::IDENTITY, trimesh, &shape_pose, &capsule).unwrap();
        assert!(!parry_says.intersecting, "parry sees no triangle");
        let c = checker.check(&far_grasp(), &config).unwrap_err();
        assert_eq!(c.kind, CollisionKind::Inside);
        // The centre is 3 or 4 cm deep; plus the capsule's radius. The report says so too.
        assert!((c.depth - (centre + 0.009)).abs() < 1e-3, "{c}");
        assert!((depth_of(&checker, &config) - (centre + 0.009)).abs() < 1e-3, "{c}");
    }
}

/// A capsule lying inside the cube along x (radius 9 mm, 20 mm between its sphere
/// centres), its axis `gap` below the top face: wholly inside, its kind is `Inside`, and
/// with its surface out through the face, `Penetration`; its depth is the radius plus
/// the axis' depth, in the check and in the report alike.
#[test]
fn capsules_inside_or_out_through_a_face_have_their_kinds() {
    let checker = cube_checker(r#"<capsule radius="0.009" length="0.02"/>"#);
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    // 15 mm deep: more than radius + tolerance from every face. 9.2 mm: within that, but
    // the capsule still 0.2 mm inside. 5 mm: 4 mm of the capsule out of the face.
    for (gap, kind) in
        [(0.015, CollisionKind::Inside), (0.0092, CollisionKind::Inside), (0.005, CollisionKind::Penetration)]
    {
        let config = at([0.0, 0.0, 0.06 - gap], lying);
        let c = checker.check(&far_grasp(), &config).unwrap_err();
        assert_eq!(c.kind, kind, "gap {gap}: {c}");
        assert!((c.depth - (gap + 0.009)).abs() < 1e-9, "gap {gap}: {c}");
        assert!((depth_of(&checker, &config) - (gap + 0.009)).abs() < 1e-9, "gap {gap}");
    }
}

/// A ball, a box and a cylinder wholly inside the cube, touching no triangle: `Inside`,
/// with the depth of the centre plus the radius of the shape's inscribed ball (its
/// deepest point is at least that deep), in the check and in the report. At the cube's
/// centre the centre alone settles it; 15 mm below the top face the shape's bounding
/// ball reaches the face, so the mesh is asked whether the shape touches it first.
#[test]
fn shapes_wholly_inside_are_inside_by_their_centre_and_inscribed_ball() {
    for (geometry, inner) in [
        (r#"<sphere radius="0.009"/>"#, 0.009),
        (r#"<box size="0.02 0.024 0.02"/>"#, 0.01),
        (r#"<cylinder radius="0.008" length="0.026"/>"#, 0.008),
    ] {
        let checker = cube_checker(geometry);
        for depth in [0.03, 0.015] {
            let config = at([0.0, 0.0, 0.06 - depth], UnitQuaternion::identity());
            let c = checker.check(&far_grasp(), &config).unwrap_err();
            assert_eq!(c.kind, CollisionKind::Inside, "{geometry} {depth}: {c}");
            assert!((c.depth - (depth + inner)).abs() < 1e-9, "{geometry} {depth}: {c}");
            assert!((depth_of(&checker, &config) - (depth + inner)).abs() < 1e-9, "{geometry} {depth}");
        }
    }
}

#[test]
fn capsule_just_touching_and_just_pushed_in() {
    let checker = cube_checker(r#"<capsule radius="0.009" length="0.04"/>"#);
    // Lying flat on the top face: the axis along x at height 0.06 + r.
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let touching = at([0.0, 0.0, 0.069], lying);
    assert!(checker.check(&far_grasp(), &touching).is_ok());
    assert!(depth_of(&checker, &touching).abs() < 1e-9);
    let pushed = at([0.0, 0.0, 0.069 - 0.001], lying);
    let c = checker.check(&far_grasp(), &pushed).unwrap_err();
    assert!((c.depth - 0.001).abs() < 1e-9, "{c}");
    // Standing on its end on the face.
    let standing = at([0.0, 0.0, 0.06 + 0.02 + 0.009 - 0.0004], UnitQuaternion::identity());
    assert!(checker.check(&far_grasp(), &standing).is_ok(), "0.4 mm is within the 0.5 mm tolerance");
    let standing = at([0.0, 0.0, 0.06 + 0.02 + 0.009 - 0.0006], UnitQuaternion::identity());
    assert!(checker.check(&far_grasp(), &standing).is_err());
}

#[test]
fn cylinder_follows_the_urdf_axis() {
    // URDF cylinders are along z (parry's along y): a 4 cm tall cylinder of radius 5 mm
    // standing on the face reaches 2 cm below its centre.
    let checker = cube_checker(r#"<cylinder radius="0.005" length="0.04"/>"#);
    let config = at([0.0, 0.0, 0.06 + 0.02 - 0.003], UnitQuaternion::identity());
    let depth = depth_of(&checker, &config);
    assert!((depth - 0.003).abs() < 1e-6, "depth {depth}");
    // Its centre 6 mm above the face: lying along y (parry's axis) it would be clear.
    let config = at([0.0, 0.0, 0.06 + 0.005 + 0.001], UnitQuaternion::identity());
    let c = checker.check(&far_grasp(), &config).unwrap_err();
    assert!((c.depth - 0.014).abs() < 1e-6, "{c}");
}

#[test]
fn a_pad_may_touch_at_its_contact_but_not_elsewhere() {
    let hand = probe_hand(r#"<sphere radius="0.009"/>"#);
    let checker = Checker::from_mesh(hand, &object::primitives::cube().mesh).unwrap();
    let config = HandConfiguration { assignment: vec![0], ..at([0.0, 0.0, 0.069 - 0.002], UnitQuaternion::identity()) };
    let here = Grasp::new(vec![Contact::new([0.0, 0.0, 0.06], [0.0, 0.0, 1.0]).unwrap()]).unwrap();
    assert!(checker.check(&here, &config).is_ok(), "2 mm at the assigned contact is the grasp");
    let elsewhere = Grasp::new(vec![Contact::new([0.0, 0.04, 0.06], [0.0, 0.0, 1.0]).unwrap()]).unwrap();
    assert!(checker.check(&elsewhere, &config).is_err(), "4 cm away it is an intrusion");
    let deep = HandConfiguration { assignment: vec![0], ..at([0.0, 0.0, 0.069 - 0.004], UnitQuaternion::identity()) };
    let c = checker.check(&here, &deep).unwrap_err();
    assert!((c.depth - 0.004).abs() < 1e-9, "{c}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let hand = probe_hand(r#"<sphere radius="0.009"/>"#);
    let mesh = object::primitives::cube().mesh;
    let bad = CollisionConfig { pad_allowance: f64::NAN, ..Default::default() };
    let e = Checker::new(hand.clone(), ObjectCollider::new(&mesh).unwrap(), bad).unwrap_err();
    assert!(e.to_string().contains("pad_allowance"), "{e}");
    // Negative and infinite tolerances too, each by name; zero is allowed.
    for value in [-1e-3, f64::INFINITY, f64::NEG_INFINITY] {
        let configs = [
            ("penetration_tolerance", CollisionConfig { penetration_tolerance: value, ..Default::default() }),
            ("pad_allowance", CollisionConfig { pad_allowance: value, ..Default::default() }),
            ("pad_reach", CollisionConfig { pad_reach: value, ..Default::default() }),
        ];
        for (what, config) in configs {
            let e = Checker::new(hand.clone(), ObjectCollider::new(&mesh).unwrap(), config).unwrap_err();
            assert!(matches!(e, Error::Tolerance { what: w, value: v } if w == what && v == value), "{e}");
        }
    }
    let zero = CollisionConfig { penetration_tolerance: 0.0, pad_allowance: 0.0, pad_reach: 0.0, ..Default::default() };
    assert!(Checker::new(hand.clone(), ObjectCollider::new(&mesh).unwrap(), zero).is_ok());
    let checker = Checker::from_mesh(hand, &mesh).unwrap();
    let wrong = HandConfiguration { joints: vec![0.1, 0.2], ..at([0.0; 3], UnitQuaternion::identity()) };
    assert!(checker.report(&far_grasp(), &wrong).is_err());
    let c = checker.check(&far_grasp(), &wrong).unwrap_err();
    assert!(matches!(c.kind, CollisionKind::InvalidConfiguration { .. }), "{c:?}");
    // Dimensions are validated where the URDF is read, so every shape reaching the
    // checker has positive sizes.
    let urdf = r#"<robot name="p"><link name="p"><collision><geometry><sphere radius="0"/></geometry></collision></link></robot>"#;
    let e = HandModel::from_urdf_str(urdf, Path::new(".")).unwrap_err();
    assert!(e.to_string().contains("radius"), "{e}");
}

#[test]
fn a_missing_link_mesh_names_the_file() {
    let hand = probe_hand(r#"<mesh filename="no/such/finger.stl"/>"#);
    let e = Checker::from_mesh(hand, &object::primitives::cube().mesh).unwrap_err();
    assert!(e.to_string().contains("finger.stl") && e.to_string().contains("probe"), "{e}");
}

#[test]
fn signed_distance_of_the_sphere_is_radial() {
    let collider = ObjectCollider::new(&object::primitives::sphere().mesh).unwrap();
    assert!(collider.is_closed());
    assert!(!ObjectCollider::new(&open_sphere()).unwrap().is_closed());
    // `closest` and `closest_within` agree with it in sign and size, with the nearest
    // point on the sphere and its outward normal.
    let centre = Point3::new(0.0, 0.0, 0.04);
    for r in [0.02, 0.039, 0.041, 0.06] {
        let p = centre + Vector3::new(1.0, 2.0, -0.5).normalize() * r;
        let (q, n, d) = collider.closest(&p);
        assert!((d - collider.signed_distance(&p)).abs() < 1e-15 && (d - (r - 0.04)).abs() < 2e-4, "r {r}: {d}");
        assert!(((q - centre).norm() - 0.04).abs() < 2e-4 && n.dot(&(q - centre).normalize()) > 0.99, "r {r}: {q} {n}");
        let (q2, n2, d2) = collider.closest_within(&p, 0.03).unwrap();
        assert_eq!((q2, n2, d2), (q, n, d), "r {r}");
    }
    assert!(collider.closest_within(&Point3::new(0.0, 0.0, 0.2), 0.03).is_none());
    // Radius 4 cm, centre at z = 4 cm.
    for r in [0.0, 0.02, 0.039, 0.041, 0.08] {
        for dir in [Vector3::x(), Vector3::new(1.0, -2.0, 0.5).normalize()] {
            let d = collider.signed_distance(&(Point3::new(0.0, 0.0, 0.04) + dir * r));
            // The tessellation lies within 0.1 mm of the true sphere.
            assert!((d - (r - 0.04)).abs() < 2e-4, "r {r}: {d}");
        }
    }
}

mod dlr {
    use super::*;
    use hand_kinematics::{IkConfig, IkSolver};

    fn workspace() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    /// A DLR Hand II configured by IK around the bundled cylinder (r = 0.03 m, 0.1 m tall).
    fn configured() -> (Checker, Grasp, HandConfiguration) {
        let hand = Hand::load(workspace().join("hands/dlr_hand_ii")).unwrap();
        let mesh = object::Mesh::load(workspace().join("objects/cylinder.obj"), Default::default()).unwrap();
        let ik = IkSolver::new(hand.clone(), IkConfig::default());
        let checker = Checker::from_mesh(hand, &mesh).unwrap();
        // A four-finger precision grasp: the thumb on −x, three fingers on +x along z.
        let r = 0.03;
        let on = |angle: f64, z: f64| {
            let n = Vector3::new(angle.cos(), angle.sin(), 0.0);
            Contact::new((n * r + Vector3::z() * (0.05 + z)).into(), n.into()).unwrap()
        };
        let grasp =
            Grasp::new(vec![on(std::f64::consts::PI, 0.0), on(0.0, 0.025), on(0.0, 0.0), on(0.0, -0.025)]).unwrap();
        let config = grasp::HandConfigurator::configure(&ik, &grasp).expect("the DLR hand reaches a cylinder grasp");
        (checker, grasp, config)
    }

    #[test]
    fn the_configured_hand_is_clear_and_a_finger_pushed_through_is_named() {
        let (checker, grasp, config) = configured();
        let report = checker.report(&grasp, &config).unwrap();
        let hit: Vec<_> = report.iter().filter_map(|r| r.collision.clone()).collect();
        assert!(hit.is_empty(), "configured by IK, the hand must be clear: {hit:?}");
        // Push one finger's flexion on by 0.5 rad: its links go into the cylinder.
        let model = &checker.hand().model;
        let finger = config.assignment[1];
        let tip_name = checker.hand().fingers[finger].spec.name.clone();
        let flexion = model.joint_index(&format!("{tip_name}_flexion")).unwrap();
        let dof = model.joints()[flexion].dof.unwrap();
        let mut pushed = config.clone();
        let (lo, hi) = model.limits()[dof];
        let step = if pushed.joints[dof] + 0.5 <= hi { 0.5 } else { -0.5 };
        assert!(pushed.joints[dof] + step >= lo);
        pushed.joints[dof] += step;
        let c = checker.check(&grasp, &pushed).unwrap_err();
        assert!(c.link.starts_with(&tip_name), "the pushed finger {tip_name} is named, got {c}");
        assert!(c.depth > 0.003, "{c}");
        // Backed off: the palm moved 5 cm away from the object, along the palm's normal.
        let mut backed = config.clone();
        let away = (config.object_from_palm.translation.vector
            - Vector3::new(0.0, 0.0, config.object_from_palm.translation.z))
        .normalize();
        backed.object_from_palm.translation.vector += away * 0.05;
        assert!(checker.check(&grasp, &backed).is_ok());
    }
}

#[test]
fn a_long_capsule_inside_with_its_centre_near_the_surface_is_inside() {
    // A 4 cm capsule of radius 2 mm lying 12 mm under the cube's top face: its centre is
    // closer to the surface than its bounding radius (22 mm), and no triangle is touched.
    let checker = cube_checker(r#"<capsule radius="0.002" length="0.04"/>"#);
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let c = checker.check(&far_grasp(), &at([0.0, 0.0, 0.048], lying)).unwrap_err();
    assert_eq!(c.kind, CollisionKind::Inside, "{c}");
    // The same for a box (parry's distance path).
    let checker = cube_checker(r#"<box size="0.04 0.004 0.004"/>"#);
    let c = checker.check(&far_grasp(), &at([0.0, 0.0, 0.048], UnitQuaternion::identity())).unwrap_err();
    assert_eq!(c.kind, CollisionKind::Inside, "{c}");
}

#[test]
fn crossed_fingers_are_a_self_collision_when_enabled() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let hand = Hand::load(root.join("hands/dlr_hand_ii")).unwrap();
    let mesh = object::primitives::cube().mesh;
    let config = CollisionConfig { self_collision: true, ..Default::default() };
    let checker = Checker::new(hand.clone(), ObjectCollider::new(&mesh).unwrap(), config).unwrap();
    let plain = Checker::from_mesh(hand, &mesh).unwrap();
    let model = &checker.hand().model;
    let mut q = vec![0.0; model.n_dofs()];
    let dof = |name: &str| model.joints()[model.joint_index(name).unwrap()].dof.unwrap();
    // Far from the object (1 m away), so only the hand itself can collide.
    let mut pose = at([1.0, 1.0, 1.0], UnitQuaternion::identity());
    pose.joints = q.clone();
    assert!(checker.check(&far_grasp(), &pose).is_ok(), "straight fingers do not touch");
    // The index swung fully toward the middle finger and the middle fully toward the index.
    q[dof("index_abduction")] = -0.645771823;
    q[dof("middle_abduction")] = 0.645771823;
    pose.joints = q;
    let c = checker.check(&far_grasp(), &pose).unwrap_err();
    assert!(matches!(c.kind, CollisionKind::SelfCollision { .. }), "{c}");
    assert!(c.link.starts_with("index") || c.link.starts_with("middle"), "{c}");
    assert!(plain.check(&far_grasp(), &pose).is_ok(), "self-collision is off by default");
}

#[test]
fn a_pad_capsule_may_sink_near_its_contact_only() {
    // A 4 cm capsule of radius 9 mm lying 2 mm deep on the cube's top face, along x.
    let checker = cube_checker(r#"<capsule radius="0.009" length="0.04"/>"#);
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let config = HandConfiguration { assignment: vec![0], ..at([0.0, 0.0, 0.069 - 0.002], lying) };
    let contact = |x: f64| Grasp::new(vec![Contact::new([x, 0.0, 0.06], [0.0, 0.0, 1.0]).unwrap()]).unwrap();
    // From its middle the whole axis is within pad_reach + r = 24 mm of the contact.
    assert!(checker.check(&contact(0.0), &config).is_ok());
    // From under one end, the axis beyond about 3 mm past the middle is not.
    let c = checker.check(&contact(-0.02), &config).unwrap_err();
    assert!((c.depth - 0.002).abs() < 1e-9, "{c}");
    let report = checker.report(&contact(-0.02), &config).unwrap();
    assert_eq!(report[0].collision.as_ref(), Some(&c));
    assert_eq!(report[0].allowed, checker.config().penetration_tolerance);
    // Tilted so that only the end over the contact sinks: the grasp.
    let tilted = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2 - 0.2);
    let end = tilted * Vector3::new(0.0, 0.0, -0.02);
    let config = HandConfiguration { assignment: vec![0], ..at([-end.x, 0.0, 0.069 - 0.002 - end.z], tilted) };
    assert!(checker.check(&contact(0.0), &config).is_ok());
    assert!(checker.check(&far_grasp(), &config).is_err(), "without the contact it is an intrusion");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// The capsule verdict (bounded queries, exact test on the unsettled pieces) against
    /// dense sampling of the axis with exact signed distances.
    #[test]
    fn capsule_verdict_matches_dense_sampling(
        sphere in proptest::bool::ANY,
        lift in -0.006..0.004f64,
        axis in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        along in -0.025..0.025f64,
        length in 0.01..0.06f64,
        contact_shift in (-0.02..0.02f64, -0.02..0.02f64),
    ) {
        let radius = 0.009;
        let mesh = if sphere { object::primitives::sphere().mesh } else { object::primitives::cube().mesh };
        let geometry = format!(r#"<capsule radius="{radius}" length="{length}"/>"#);
        let checker = Checker::from_mesh(probe_hand(&geometry), &mesh).unwrap();
        // A surface point on top, and the capsule's axis passing `radius + lift` above it.
        let top = if sphere { Point3::new(0.0, 0.0, 0.08) } else { Point3::new(0.0, 0.0, 0.06) };
        let dir = Vector3::new(axis.0, axis.1, axis.2 + 1e-3).normalize();
        let up = Vector3::z();
        let centre = top + up * (radius + lift) + dir * along;
        let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &dir).unwrap_or_else(UnitQuaternion::identity);
        let config = HandConfiguration { assignment: vec![0], ..at(centre.coords.into(), rotation) };
        let c = top + Vector3::new(contact_shift.0, contact_shift.1, 0.0);
        let grasp = Grasp::new(vec![Contact::new(c.coords.into(), [0.0, 0.0, 1.0]).unwrap()]).unwrap();
        // Dense reference.
        let cfg = checker.config();
        let (a, b) = (centre - dir * (0.5 * length), centre + dir * (0.5 * length));
        let samples: Vec<(Point3<f64>, f64)> = (0..=4000)
            .map(|i| a + (b - a) * (i as f64 / 4000.0))
            .map(|x| (x, checker.object().signed_distance(&x)))
            .collect();
        let inside = samples.iter().all(|(_, sd)| *sd < -radius);
        let margin = samples
            .iter()
            .map(|(x, sd)| {
                let near = !inside && (x - c).norm() <= cfg.pad_reach + radius;
                let allowed = if near { cfg.pad_allowance } else { cfg.penetration_tolerance };
                radius - sd - allowed
            })
            .fold(f64::NEG_INFINITY, f64::max);
        proptest::prop_assume!(margin.abs() > 5e-5);
        let verdict = checker.check(&grasp, &config);
        proptest::prop_assert_eq!(verdict.is_err(), margin > 0.0, "margin {} m: {:?}", margin, verdict);
        let clear = checker.is_clear_on(&grasp, &config, &[true]).unwrap();
        proptest::prop_assert_eq!(clear, verdict.is_ok());
        let report = checker.report(&grasp, &config).unwrap();
        proptest::prop_assert_eq!(report[0].collision.clone(), verdict.err());
        // The report's depth: exact while the axis is outside (to the samples' spacing,
        // 15 µm at most, halved by the Lipschitz bound); where it crosses the surface, the
        // deepest of probes half a radius apart, so within a quarter radius below the
        // deepest sample; wholly inside, at least the shallowest point's; `-inf` only when
        // every sample is clear by more than the tolerance.
        let deepest = samples.iter().map(|(_, sd)| radius - sd).fold(f64::NEG_INFINITY, f64::max);
        let depth = report[0].depth;
        let spacing = length / 4000.0;
        let crossing = samples.iter().any(|(_, sd)| *sd < 0.0) && samples.iter().any(|(_, sd)| *sd > 0.0);
        if depth == f64::NEG_INFINITY {
            proptest::prop_assert!(deepest < -cfg.penetration_tolerance + spacing, "deepest sample {}", deepest);
        } else if crossing {
            proptest::prop_assert!(depth <= deepest + spacing, "{} against {}", depth, deepest);
            proptest::prop_assert!(depth >= deepest - 0.25 * radius - spacing, "{} against {}", depth, deepest);
        } else if samples[0].1 > 0.0 {
            proptest::prop_assert!((depth - deepest).abs() <= spacing, "{} against {}", depth, deepest);
        } else {
            // Wholly inside: at least as deep as the shallowest point of the axis.
            let shallowest = samples.iter().map(|(_, sd)| radius - sd).fold(f64::INFINITY, f64::min);
            proptest::prop_assert!(depth >= shallowest - spacing && depth <= deepest + spacing, "{}", depth);
        }
    }
}

/// A finger-like link mesh: a capsule of radius 9 mm and 58 mm long, revolved with 24
/// segments (hundreds of hull vertices, as a scanned link), written to a temporary OBJ.
fn finger_mesh() -> std::path::PathBuf {
    let (r, h) = (0.009, 0.02);
    let mut profile = Vec::new();
    for i in 0..=8 {
        let a = std::f64::consts::FRAC_PI_2 * i as f64 / 8.0;
        profile.push((r * a.sin(), -h - r * a.cos()));
    }
    for i in 0..=8 {
        let a = std::f64::consts::FRAC_PI_2 * i as f64 / 8.0;
        profile.push((r * a.cos(), h + r * a.sin()));
    }
    let mesh = object::primitives::revolve(&profile, 24);
    let path = std::env::temp_dir().join(format!("collision-finger-{}.obj", std::process::id()));
    std::fs::write(&path, mesh.to_obj_string("test finger")).unwrap();
    path
}

/// The cube and the sphere primitives as one mesh of two closed, overlapping bodies (the
/// cube's top face lies inside the sphere), as a convex decomposition gives.
fn overlapping_bodies() -> object::Mesh {
    let (a, b) = (object::primitives::cube().mesh, object::primitives::sphere().mesh);
    let offset = a.vertices().len() as u32;
    let vertices = a.vertices().iter().chain(b.vertices()).copied().collect();
    let triangles = a.triangles().iter().copied().chain(b.triangles().iter().map(|t| t.map(|v| v + offset))).collect();
    object::Mesh::new(vertices, triangles).unwrap()
}

/// The sphere primitive without its bottom cap: an open mesh.
fn open_sphere() -> object::Mesh {
    let mesh = object::primitives::sphere().mesh;
    let keep: Vec<[u32; 3]> =
        mesh.triangles().iter().copied().filter(|t| t.iter().any(|&v| mesh.vertices()[v as usize].z > 0.005)).collect();
    object::Mesh::new(mesh.vertices().to_vec(), keep).unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]

    /// A mesh link (a convex hull of hundreds of vertices): the checks, which skip what
    /// cannot change the verdict (climbing support points, Lipschitz-skipped probes,
    /// triangles bounded by separating axes), give the verdict of the report, which
    /// brackets the depth of every triangle in the link's box and asks every probe: on the cube, the sphere, an
    /// open sphere and two overlapping bodies, at the top of the ball and inside it above
    /// the cube's top face (where the nearest face, and with it the sign, changes between
    /// the bodies: there the probes cannot be skipped by the Lipschitz bound).
    #[test]
    fn mesh_link_checks_agree_with_the_full_report(
        object in 0usize..5,
        lift in -0.005..0.001f64,
        turn in (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64),
        offset in (-0.01..0.01f64, -0.01..0.01f64),
        contact_shift in (-0.02..0.02f64, -0.02..0.02f64),
    ) {
        let path = finger_mesh();
        let geometry = format!(r#"<mesh filename="{}" scale="1 0.8 0.6"/>"#, path.display());
        let mesh = match object {
            0 => object::primitives::cube().mesh,
            1 => object::primitives::sphere().mesh,
            2 => open_sphere(),
            _ => overlapping_bodies(),
        };
        let checker = Checker::from_mesh(probe_hand(&geometry), &mesh).unwrap();
        let top = match object {
            0 => Point3::new(0.0, 0.0, 0.06),
            4 => Point3::new(0.0, 0.0, 0.064),
            _ => Point3::new(0.0, 0.0, 0.08),
        };
        let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(turn.0, turn.1, turn.2));
        // The link's lowest point `lift` above the top of the object.
        let lowest = object::Mesh::load(&path, object::LoadOptions::default())
            .unwrap()
            .vertices()
            .iter()
            .map(|v| (rotation * Vector3::new(v.x, 0.8 * v.y, 0.6 * v.z)).z)
            .fold(f64::INFINITY, f64::min);
        let centre = top + Vector3::new(offset.0, offset.1, lift - lowest);
        let config = HandConfiguration { assignment: vec![0], ..at(centre.coords.into(), rotation) };
        let c = top + Vector3::new(contact_shift.0, contact_shift.1, 0.0);
        let grasp = Grasp::new(vec![Contact::new(c.coords.into(), [0.0, 0.0, 1.0]).unwrap()]).unwrap();
        let verdict = checker.check(&grasp, &config);
        let clear = checker.is_clear_on(&grasp, &config, &[true]).unwrap();
        let report = checker.report(&grasp, &config).unwrap();
        std::fs::remove_file(&path).ok();
        // The deepest probe, skipping probes by the Lipschitz bound, against every probe.
        let shape = &checker.shapes[0];
        let world = checker.shape_pose(&checker.poses(&config).unwrap(), &config.object_from_palm, shape);
        let centre = world * shape.center;
        let deepest = checker.deepest_probe(shape, &world, (checker.object().signed_distance(&centre), centre), None);
        let every = shape
            .probes
            .iter()
            .map(|p| p.radius - checker.object().signed_distance(&(world * p.local)))
            .fold(f64::NEG_INFINITY, f64::max);
        proptest::prop_assert_eq!(deepest.0, every);
        proptest::prop_assert_eq!(clear, verdict.is_ok());
        proptest::prop_assert_eq!(report[0].collision.is_some(), verdict.is_err(), "{:?} against {:?}", report[0], verdict);
        if let (Err(check), Some(full)) = (&verdict, &report[0].collision) {
            proptest::prop_assert_eq!(&check.kind, &full.kind);
            // A check stops at a probe beyond every allowance; below that its depth is the
            // report's (to rounding: a bound and a bracket may round a touching triangle apart).
            let beyond = checker.config().pad_allowance.max(checker.config().penetration_tolerance);
            let rounding = 1e-12;
            proptest::prop_assert!(check.depth <= full.depth + rounding);
            proptest::prop_assert!(
                check.depth > beyond || (check.depth - full.depth).abs() <= rounding,
                "{} against {}", check.depth, full.depth
            );
        }
    }
}

/// A palm pose with a NaN or an infinity is a typed error (a collision of kind
/// `InvalidConfiguration` from `check`), not a verdict: every distance to it is NaN, and
/// NaN compares as clear.
#[test]
fn a_non_finite_palm_pose_is_a_typed_error() {
    let path = finger_mesh();
    let mesh = format!(r#"<mesh filename="{}" scale="1 0.8 0.6"/>"#, path.display());
    for geometry in [mesh.as_str(), r#"<capsule radius="0.009" length="0.04"/>"#, r#"<box size="0.02 0.02 0.04"/>"#] {
        let checker = Checker::from_mesh(probe_hand(geometry), &object::primitives::cube().mesh).unwrap();
        for bad in [f64::NAN, f64::INFINITY] {
            let mut config = at([0.0, 0.0, 0.07], UnitQuaternion::identity());
            config.object_from_palm.translation.vector.x = bad;
            let c = checker.check(&far_grasp(), &config).unwrap_err();
            assert!(matches!(c.kind, grasp::CollisionKind::InvalidConfiguration { .. }), "{geometry}: {c:?}");
            assert!(c.to_string().contains("palm"), "{c}");
            assert!(checker.is_clear_on(&far_grasp(), &config, &[true]).is_err());
            assert!(checker.report(&far_grasp(), &config).is_err());
            let mut turned = at([0.0, 0.0, 0.07], UnitQuaternion::identity());
            turned.object_from_palm.rotation =
                UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(bad, 0.0, 0.0, 0.0));
            assert!(checker.check(&far_grasp(), &turned).is_err(), "{geometry}: rotation {bad}");
        }
    }
    std::fs::remove_file(&path).ok();
}

/// With a table, a link reaching below it is a collision of its own kind, with the depth
/// of its lowest point (a ball's centre less its radius) below the table; a table height
/// that is not finite is a typed error.
#[test]
fn a_link_below_the_table_collides() {
    let hand = || probe_hand(r#"<sphere radius="0.009"/>"#);
    let cube = object::primitives::cube().mesh;
    // Beside the cube (its faces at x = ±0.03), the ball's centre 4 mm above the floor.
    let config = at([0.06, 0.0, 0.004], UnitQuaternion::identity());
    let floating = Checker::from_mesh(hand(), &cube).unwrap();
    assert!(floating.check(&far_grasp(), &config).is_ok());
    let on_table = |table| {
        let config = CollisionConfig { table: Some(table), ..Default::default() };
        Checker::new(hand(), ObjectCollider::new(&cube).unwrap(), config)
    };
    let checker = on_table(0.0).unwrap();
    let c = checker.check(&far_grasp(), &config).unwrap_err();
    assert_eq!(c.kind, CollisionKind::BelowTable);
    assert!((c.depth - 0.005).abs() < 1e-12, "{c}");
    assert!(c.to_string().contains("below the table"), "{c}");
    assert!(!checker.is_clear_on(&far_grasp(), &config, &[true]).unwrap());
    assert_eq!(checker.report(&far_grasp(), &config).unwrap()[0].collision, Some(c));
    // Within the penetration tolerance, and above it, it is clear.
    assert!(on_table(-0.0045).unwrap().check(&far_grasp(), &config).is_ok());
    assert!(checker.check(&far_grasp(), &at([0.06, 0.0, 0.01], UnitQuaternion::identity())).is_ok());
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(matches!(on_table(bad), Err(Error::Table { .. })), "{bad}");
    }
}

/// A capsule's probes along its axis: both ends, at most half the radius apart, and no
/// more of them than that needs.
#[test]
fn axis_probes_are_half_a_radius_apart_from_end_to_end() {
    for (length, radius) in [(0.0, 0.01), (0.003, 0.01), (0.1, 0.01), (0.1, 0.003), (0.0125, 0.005)] {
        let (a, b) = (Point3::new(0.01, 0.0, -0.5 * length), Point3::new(0.01, 0.0, 0.5 * length));
        let probes = axis_probes(a, b, radius);
        assert_eq!(probes[0].local, a);
        assert!((probes[probes.len() - 1].local - b).norm() < 1e-15);
        for w in probes.windows(2) {
            assert!((w[1].local - w[0].local).norm() <= 0.5 * radius * (1.0 + 1e-12), "{length} {radius}");
        }
        assert!(probes.iter().all(|p| p.radius == radius));
        let gaps = probes.len() - 1;
        assert!(gaps == 1 || (gaps - 1) as f64 * 0.5 * radius < length, "{length} {radius}: {gaps} gaps");
    }
}

/// The probes' chain is the Z-order (Morton) curve: on the 2 × 2 × 2 grid, x varies
/// fastest, then y, then z, and the order does not depend on the input's.
#[test]
fn the_probe_chain_is_the_z_order() {
    let grid: Vec<Point3<f64>> =
        (0..8).map(|i| Point3::new(f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2))).collect();
    let mut shuffled = grid.clone();
    shuffled.reverse();
    shuffled.swap(1, 5);
    assert_eq!(chain(&shuffled), grid);
    // Finer: a 4 × 4 × 4 grid, each point's code the interleaving of its cell's bits.
    let fine: Vec<Point3<f64>> =
        (0..64).map(|i| Point3::new(f64::from(i % 4), f64::from(i / 4 % 4), f64::from(i / 16))).collect();
    let morton = |p: &Point3<f64>| {
        let (x, y, z) = (p.x as u32, p.y as u32, p.z as u32);
        (0..2).map(|b| ((x >> b & 1) | (y >> b & 1) << 1 | (z >> b & 1) << 2) << (3 * b)).sum::<u32>()
    };
    let chained = chain(&fine);
    assert!(chained.windows(2).all(|w| morton(&w[0]) < morton(&w[1])), "{chained:?}");
}

/// Which shape pairs the self-collision check tests, by link name: a tree of boxes where
/// the palm carries a link `a` across a gap, `a` carries `c` (two shapes) through the
/// shapeless link `b`, and the palm also carries the slider `d` (x from 0.1 to 0.3 m) and
/// the fixed `e`, which `d` overlaps at the middle of its range, x = 0.2 m, and nowhere
/// near either end. Left out: the pairs within a link (c–c), between a link and its
/// nearest ancestor with shapes, even across a gap or a shapeless link (palm–a, palm–d,
/// palm–e, a–c), and the pair that overlaps at mid-range (d–e).
#[test]
fn self_collision_leaves_out_neighbours_and_overlaps_at_mid_range() {
    let cube = |xyz: &str, size: f64| {
        format!(
            r#"<collision><origin xyz="{xyz}"/><geometry><box size="{size} {size} {size}"/></geometry></collision>"#
        )
    };
    let urdf = format!(
        r#"<robot name="tree">
  <link name="palm">{}</link>
  <link name="a">{}</link>
  <link name="b"/>
  <link name="c">{}{}</link>
  <link name="d">{}</link>
  <link name="e">{}</link>
  <joint name="j_a" type="fixed"><parent link="palm"/><child link="a"/><origin xyz="0 0 0.05"/></joint>
  <joint name="j_b" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 0.02"/></joint>
  <joint name="j_c" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.02"/></joint>
  <joint name="j_d" type="prismatic"><parent link="palm"/><child link="d"/><axis xyz="1 0 0"/>
    <limit lower="0.1" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="j_e" type="fixed"><parent link="palm"/><child link="e"/></joint>
</robot>"#,
        cube("0 0 0", 0.04),
        cube("0 0 0.03", 0.02),
        cube("0 0 0.02", 0.01),
        cube("0 0 0.04", 0.01),
        cube("0 0 0.08", 0.02),
        cube("0.2 0 0.08", 0.02),
    );
    let hand = one_finger_hand(&urdf, "c");
    let mesh = object::primitives::cube().mesh;
    let config = CollisionConfig { self_collision: true, ..Default::default() };
    let checker = Checker::new(hand, ObjectCollider::new(&mesh).unwrap(), config).unwrap();
    let links = checker.hand().model.links();
    let name = |s: usize| links[checker.shapes[s].link].name.as_str();
    let mut pairs: Vec<(&str, &str)> = checker
        .self_pairs
        .iter()
        .map(|&(i, j)| if name(i) < name(j) { (name(i), name(j)) } else { (name(j), name(i)) })
        .collect();
    pairs.sort_unstable();
    let expected =
        [("a", "d"), ("a", "e"), ("c", "d"), ("c", "d"), ("c", "e"), ("c", "e"), ("c", "palm"), ("c", "palm")];
    assert_eq!(pairs, expected);
    // So `d` over `e` is no self-collision, though the two overlap there.
    let mut pose = at([1.0, 1.0, 1.0], UnitQuaternion::identity());
    pose.joints = vec![0.2];
    assert!(checker.check(&far_grasp(), &pose).is_ok());
}

/// A closed cube of side `side` (m) centred on the origin, each face an `n` × `n` grid of
/// squares cut in two.
fn fine_cube(side: f64, n: u32) -> object::Mesh {
    let mut index = std::collections::HashMap::new();
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut vertex = |key: [u32; 3]| {
        *index.entry(key).or_insert_with(|| {
            vertices.push(Point3::from(key.map(|k| side * (f64::from(k) / f64::from(n) - 0.5))));
            vertices.len() as u32 - 1
        })
    };
    for axis in 0..3 {
        let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
        for high in [false, true] {
            for u in 0..n {
                for v in 0..n {
                    let corner = |du: u32, dv: u32| {
                        let mut key = [0; 3];
                        key[axis] = if high { n } else { 0 };
                        (key[b], key[c]) = (u + du, v + dv);
                        key
                    };
                    let [p, q, r, s] = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)].map(&mut vertex);
                    // b × c is the axis, so (b, c) order faces out on the high side.
                    if high {
                        triangles.extend([[p, q, r], [p, r, s]]);
                    } else {
                        triangles.extend([[p, r, q], [p, s, r]]);
                    }
                }
            }
        }
    }
    object::Mesh::new(vertices, triangles).unwrap()
}

/// A needle, a 0.3 mm square box 30 mm long, stuck 2.5 mm deep into a 6 mm cube whose
/// faces are cut into 0.25 mm triangles, with a 1 mm tolerance: a collision 2.5 mm deep.
/// The box's first probe, its centre, lies 12.5 mm outside; only its far corners are deep.
/// No triangle sinks into the needle by more than about 0.55 mm (it can be slid off sideways),
/// so the depth must come from the probes after the first, and the yes/no check
/// (`is_clear_on`) must not stop at a first probe shallower than the depth it may stop at.
#[test]
fn a_needle_deep_in_a_fine_mesh_is_found_by_its_late_probes() {
    let mesh = fine_cube(0.006, 24);
    assert!(mesh.report().is_closed_solid());
    assert!(mesh.mass_properties().volume.is_some_and(|v| (v - 0.006f64.powi(3)).abs() < 1e-15));
    let config = CollisionConfig { penetration_tolerance: 1e-3, ..Default::default() };
    let checker =
        Checker::new(probe_hand(r#"<box size="0.0003 0.0003 0.03"/>"#), ObjectCollider::new(&mesh).unwrap(), config)
            .unwrap();
    for flip in [UnitQuaternion::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)]
    {
        let pose = at([1e-4, 7e-5, 0.003 - 0.0025 + 0.015], flip);
        let c = checker.check(&far_grasp(), &pose).unwrap_err();
        assert!((c.depth - 0.0025).abs() < 1e-9, "{c}");
        assert!((depth_of(&checker, &pose) - 0.0025).abs() < 1e-9);
        assert!(!checker.is_clear_on(&far_grasp(), &pose, &[true]).unwrap(), "the yes/no check");
        // 0.5 mm deep is within the tolerance.
        let shallow = at([1e-4, 7e-5, 0.003 - 0.0005 + 0.015], flip);
        assert!(checker.check(&far_grasp(), &shallow).is_ok());
        assert!(checker.is_clear_on(&far_grasp(), &shallow, &[true]).unwrap());
    }
}

/// A cube's corner pushed 2 mm into a wide box's face, off its centre: the box's probes
/// (its centre's inscribed ball and its corners) are all clear of the cube, so only the
/// triangle search finds the depth. Its bounds on each triangle (the box's extent past the triangle's plane, either
/// way, and past its nearest point toward the box's centre) must not depend on where the
/// frame's origin is: the same depth with the cube's corner 10 µm off the origin on
/// either side, and 0.17 to 0.87 m from it.
#[test]
fn a_corner_into_a_face_is_found_by_the_triangles_wherever_the_origin_is() {
    let hand = || probe_hand(r#"<box size="0.1 0.1 0.02"/>"#);
    let cube = object::primitives::cube().mesh;
    let (low, _) = cube.bounding_box();
    // Out of the cube's lowest corner, along the diagonal; the box's local z along it.
    let out = -Vector3::new(1.0, 1.0, 1.0).normalize();
    let turn = UnitQuaternion::rotation_between(&Vector3::z(), &out).unwrap();
    for corner in [[1e-5; 3], [-1e-5; 3], [0.1; 3], [-0.2, 0.05, 0.3], [-0.5; 3]] {
        let shift = Vector3::from(corner) - low.coords;
        let vertices: Vec<Point3<f64>> = cube.vertices().iter().map(|v| v + shift).collect();
        let moved = object::Mesh::new(vertices, cube.triangles().to_vec()).unwrap();
        let checker = Checker::from_mesh(hand(), &moved).unwrap();
        let c = Point3::from(corner);
        for (sink, collides) in [(0.002, true), (0.0004, false)] {
            // 3 cm off the face's centre, beyond the reach of the centre's inscribed ball.
            let centre: Point3<f64> = c + (0.01 - sink) * out + turn * Vector3::new(0.03, 0.0, 0.0);
            let config = at(centre.coords.into(), turn);
            assert!(
                checker.shapes[0]
                    .probes
                    .iter()
                    .all(|p| checker.object.nearest(&(centre + turn * p.local.coords)).0 > p.radius + 0.01),
                "every probe is 1 cm clear"
            );
            let depth = depth_of(&checker, &config);
            assert!((depth - sink).abs() < 1e-6, "corner {corner:?}, sink {sink}: depth {depth}");
            assert_eq!(checker.check(&far_grasp(), &config).is_err(), collides, "corner {corner:?}, sink {sink}");
            assert_eq!(!checker.is_clear_on(&far_grasp(), &config, &[true]).unwrap(), collides, "{corner:?} {sink}");
            if collides {
                let found = checker.check(&far_grasp(), &config).unwrap_err();
                assert!((found.depth - sink).abs() < 1e-6, "corner {corner:?}: {found}");
            }
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

    /// A box at a random turn pushed up to 6 mm into (or held up to 3 mm off) a cube near
    /// one of its corners, edges or faces, with the whole scene moved up to 1 m: the check
    /// (probes, then the triangles its bounds cannot skip) gives the verdict of the report,
    /// which brackets the depth of every triangle in the box's reach, and the same depth below the
    /// allowance it may stop at; and both give the depths of the scene unmoved.
    #[test]
    fn box_checks_agree_with_the_full_report_anywhere(
        size in (0.003..0.1f64, 0.003..0.1f64, 0.003..0.1f64),
        turn in (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64),
        spot in (0usize..8, 0.0..1.0f64, 0usize..3),
        toward in (-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64),
        sink in -0.003..0.006f64,
        shift in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
    ) {
        box_scene_checks_as_reported(size, turn, spot, toward, sink, shift)?;
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]

    /// The triangle search's bound is one: a triangle that sinks into a box, a cylinder
    /// or a capsule (random sizes, turns and places, all within 2 cm) by at least the
    /// certified lower bound of [`depth::penetration`] sinks no deeper than `sink_bound`, and `sink_bound` with a floor
    /// returns either its full value or one at most the floor.
    #[test]
    fn the_sink_bound_bounds_the_penetration_depth(
        corners in proptest::collection::vec((-0.02..0.02f64, -0.02..0.02f64, -0.02..0.02f64), 3),
        kind in 0usize..3,
        size in (0.002..0.03f64, 0.002..0.03f64, 0.002..0.03f64),
        turn in (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64),
        place in (-0.02..0.02f64, -0.02..0.02f64, -0.02..0.02f64),
        floor in -0.01..0.01f64,
    ) {
        let [a, b, c] = [0, 1, 2].map(|i| Vector::new(corners[i].0, corners[i].1, corners[i].2));
        let triangle = Triangle::new(a, b, c);
        let shape: Box<dyn Shape> = match kind {
            0 => Box::new(Cuboid::new(Vector::new(size.0, size.1, size.2))),
            1 => Box::new(Cylinder::new(size.0, size.1)),
            _ => Box::new(Capsule::new_z(size.0, size.1)),
        };
        let world = Isometry3::from_parts(
            Translation3::new(place.0, place.1, place.2),
            UnitQuaternion::from_scaled_axis(Vector3::new(turn.0, turn.1, turn.2)),
        );
        let at_pose = pose(&world);
        let centre = point(&Point3::new(place.0, place.1, place.2));
        let support = shape.as_support_map().unwrap();
        let bound = sink_bound(support, &at_pose, &triangle, centre, f64::NEG_INFINITY);
        if let Some(hit) = depth::penetration(&triangle, &Pose::IDENTITY, support, &at_pose) {
            proptest::prop_assert!(hit.lower <= bound + 1e-12, "sinks {} past the bound {}", hit.lower, bound);
        }
        let early = sink_bound(support, &at_pose, &triangle, centre, floor);
        proptest::prop_assert!(early == bound || (early <= floor && early >= bound), "{} {} {}", early, bound, floor);
    }
}

/// The bound is tight where the triangle's plane is the way out: a 2 cm box face down on
/// a wide triangle, 2 mm into it or 1 mm above it, is bounded by its depth past the plane.
#[test]
fn the_sink_bound_is_the_depth_of_a_box_face_down_on_a_triangle() {
    let triangle = Triangle::new(Vector::new(-1.0, -1.0, 0.0), Vector::new(1.0, -1.0, 0.0), Vector::new(0.0, 1.0, 0.0));
    let cuboid = Cuboid::new(Vector::new(0.01, 0.01, 0.01));
    for sink in [0.002, -0.001] {
        let centre = Point3::new(0.001, -0.002, 0.01 - sink);
        let at_pose = pose(&Isometry3::translation(centre.x, centre.y, centre.z));
        let bound = sink_bound(&cuboid, &at_pose, &triangle, point(&centre), f64::NEG_INFINITY);
        assert!((bound - sink).abs() < 1e-15, "sink {sink}: bound {bound}");
    }
}

/// The scene of `box_checks_agree_with_the_full_report_anywhere`.
fn box_scene_checks_as_reported(
    size: (f64, f64, f64),
    turn: (f64, f64, f64),
    spot: (usize, f64, usize),
    toward: (f64, f64, f64),
    sink: f64,
    shift: (f64, f64, f64),
) -> Result<(), proptest::test_runner::TestCaseError> {
    let geometry = format!(r#"<box size="{} {} {}"/>"#, size.0, size.1, size.2);
    let cube = object::primitives::cube().mesh;
    let (low, high) = cube.bounding_box();
    // A corner, or a point along one of its three edges (the fraction `spot.1`).
    let corner = Vector3::new(
        if spot.0 & 1 == 0 { low.x } else { high.x },
        if spot.0 & 2 == 0 { low.y } else { high.y },
        if spot.0 & 4 == 0 { low.z } else { high.z },
    );
    let mut target = corner;
    let along = spot.2;
    target[along] =
        low[along] + (high[along] - low[along]) * if corner[along] == low[along] { spot.1 } else { 1.0 - spot.1 };
    let middle = (low.coords + high.coords) / 2.0;
    let dir = ((target - middle).normalize() + Vector3::new(toward.0, toward.1, toward.2)).normalize();
    let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(turn.0, turn.1, turn.2));
    let local = rotation.inverse() * dir;
    let reach = 0.5 * (size.0 * local.x.abs() + size.1 * local.y.abs() + size.2 * local.z.abs());
    let centre = target + dir * (reach - sink);
    let scene = |offset: Vector3<f64>| {
        let vertices: Vec<Point3<f64>> = cube.vertices().iter().map(|v| v + offset).collect();
        let moved = object::Mesh::new(vertices, cube.triangles().to_vec()).unwrap();
        let checker = Checker::from_mesh(probe_hand(&geometry), &moved).unwrap();
        let config = at((centre + offset).into(), rotation);
        let verdict = checker.check(&far_grasp(), &config);
        let clear = checker.is_clear_on(&far_grasp(), &config, &[true]).unwrap();
        let report = checker.report(&far_grasp(), &config).unwrap().remove(0);
        (verdict, clear, report, checker.config().pad_allowance.max(checker.config().penetration_tolerance))
    };
    let (verdict, clear, report, beyond) = scene(Vector3::new(shift.0, shift.1, shift.2));
    proptest::prop_assert_eq!(clear, verdict.is_ok());
    proptest::prop_assert_eq!(report.collision.is_some(), verdict.is_err(), "{:?} against {:?}", report, verdict);
    if let Err(check) = &verdict {
        // Rounding: the brackets' and the bounds' on coordinates up to 1 m.
        let rounding = 1e-9;
        proptest::prop_assert!(check.depth <= report.depth + rounding, "{} against {}", check.depth, report.depth);
        proptest::prop_assert!(
            check.depth > beyond || (check.depth - report.depth).abs() <= rounding,
            "{} against {}",
            check.depth,
            report.depth
        );
    }
    let (unmoved, _, unmoved_report, _) = scene(Vector3::zeros());
    proptest::prop_assert_eq!(unmoved.is_ok(), verdict.is_ok());
    if report.depth.is_finite() {
        proptest::prop_assert!(
            (unmoved_report.depth - report.depth).abs() < 1e-9,
            "{} moved, {} not",
            report.depth,
            unmoved_report.depth
        );
    }
    Ok(())
}

/// A scene that parry's EPA got wrong once moved (1.41 mm for the triangles of a cube's
/// edge in a thin box, 1.73 mm by the separating axes, and by parry unmoved): now the same
/// depth in both places.
#[test]
fn a_box_on_an_edge_has_its_depth_a_metre_away() {
    let size = (0.04749460096646756, 0.003, 0.09424116350375339);
    let turn = (-1.2887758327722296, 0.7322310690625604, 2.3066560630558572);
    let (toward, sink) = ((0.269055857351763, -0.026213515260232672, 0.0), 0.005430705958774907);
    box_scene_checks_as_reported(
        size,
        turn,
        (2, 0.36399204412961284, 1),
        toward,
        sink,
        (0.5034458602473576, -0.8805717875149509, 0.0),
    )
    .unwrap();
}

/// A 4 cm box lying 0.7 to 0.95 mm deep on the cube's top face, its assigned contact under
/// one end, its middle or the other end: its deepest points (two or four bottom corners,
/// and the face's triangles) tie.
/// The check and the report must take the same one, since the allowance depends on how
/// far it lies from the contact. (Where a triangle's bracketed depth came out above a
/// tied probe's by rounding, 10⁻¹⁸ m, a report once took the triangle and a check the
/// probe: the Schunk SDH on the pybullet mug in the suite over `../shared/data`. A
/// triangle now replaces the probes' deepest point only when deeper by more than
/// `depth::DEEPER_BY`; these boxes tie without that margin too.)
#[test]
fn a_box_lying_flat_gets_one_verdict_from_check_and_report() {
    let checker = cube_checker(r#"<box size="0.04 0.01 0.01"/>"#);
    // Rolled about its length, so that one bottom edge is deepest (its two corners and
    // the face's triangles tie), and sunk by various amounts, for various roundings.
    for (i, roll) in [0.0f64, 0.05, 0.3, -0.2].into_iter().enumerate() {
        for k in 0..25 {
            let sink = 0.0007 + 1e-5 * f64::from(k) + 1e-7 * i as f64;
            let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
            let lowest = 0.005 * (roll.cos() + roll.sin().abs());
            let config = HandConfiguration { assignment: vec![0], ..at([0.001, -0.002, 0.06 + lowest - sink], turn) };
            let end = Vector3::new(0.018, 0.0, 0.0);
            for x in [-1.0, 0.0, 1.0] {
                let c = [0.001 + x * end.x, -0.002 + x * end.y, 0.06];
                let contact = Grasp::new(vec![Contact::new(c, [0.0, 0.0, 1.0]).unwrap()]).unwrap();
                let verdict = checker.check(&contact, &config);
                let report = checker.report(&contact, &config).unwrap().remove(0);
                assert_eq!(report.collision, verdict.clone().err(), "roll {roll}, sink {sink}, contact at {c:?}");
                assert_eq!(checker.is_clear_on(&contact, &config, &[true]).unwrap(), verdict.is_ok());
                assert!((report.depth - sink).abs() < 1e-12, "{report:?}");
            }
        }
    }
}

/// The collision bench's mesh finger on its rounded cylinder (the side cut into 9 cm
/// tall slivers): 32 poses, its flat side sunk 0 to 4 mm with its assigned contact under
/// its middle, along the cylinder or across it. Up to the pad's 3 mm it may sink; deeper
/// it collides; and check and report agree. (A first version of the depth's point, the
/// foot's barycentric coordinates in the hull's nearest facet clamped one by one, put it
/// 17.6 mm from the contact on the pose sunk 0.57 mm, beyond the pad's reach, and the
/// pad's allowance was lost. The point is now taken in the facet, of those coplanar with
/// the nearest, that holds the foot.)
#[test]
fn a_mesh_finger_on_a_cylinder_may_sink_by_the_pad_allowance() {
    let rim = 0.005;
    let (radius, height) = (0.03, 0.1);
    let arc = |c: (f64, f64), a0: f64, a1: f64| -> Vec<(f64, f64)> {
        (0..=30)
            .map(|i| a0 + (a1 - a0) * f64::from(i) / 30.0)
            .map(|a| (c.0 + rim * a.cos(), c.1 + rim * a.sin()))
            .collect()
    };
    let mut profile = vec![(0.0, 0.0)];
    profile.extend(arc((radius - rim, rim), -std::f64::consts::FRAC_PI_2, 0.0));
    profile.extend(arc((radius - rim, height - rim), 0.0, std::f64::consts::FRAC_PI_2));
    profile.push((0.0, height));
    let cylinder = object::primitives::revolve(&profile, 128);
    let shared = finger_mesh();
    let path = shared.with_extension("pad.obj");
    std::fs::copy(&shared, &path).unwrap();
    let geometry = format!(r#"<mesh filename="{}" scale="1 0.8 0.6"/>"#, path.display());
    let checker = Checker::from_mesh(probe_hand(&geometry), &cylinder).unwrap();
    std::fs::remove_file(&path).ok();
    for i in 0..32 {
        let angle = f64::from(i) * 0.7;
        let n = Vector3::new(angle.cos(), angle.sin(), 0.0);
        let sink = 0.004 * f64::from(i % 8) / 7.0;
        let z = 0.03 + 0.001 * f64::from(i);
        let axis = if i % 2 == 0 { Vector3::z() } else { Vector3::z().cross(&n) };
        let rotation = UnitQuaternion::from_matrix(&nalgebra::Matrix3::from_columns(&[n.cross(&axis), n, axis]));
        let centre = n * (radius + 0.0072 - sink) + Vector3::z() * z;
        let config = HandConfiguration { assignment: vec![0], ..at(centre.into(), rotation) };
        let contact =
            Grasp::new(vec![Contact::new((n * radius + Vector3::z() * z).into(), n.into()).unwrap()]).unwrap();
        let verdict = checker.check(&contact, &config);
        let report = checker.report(&contact, &config).unwrap().remove(0);
        assert_eq!(report.collision, verdict.clone().err(), "pose {i}");
        assert_eq!(verdict.is_ok(), sink < 0.003, "pose {i}, sunk {sink}: {verdict:?}");
        assert_eq!(checker.is_clear_on(&contact, &config, &[true]).unwrap(), verdict.is_ok());
    }
}
