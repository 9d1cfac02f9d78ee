use super::*;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

fn hands_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../hands")
}

fn hand(name: &str) -> Hand {
    Hand::load(hands_dir().join(name)).unwrap()
}

/// The joint vector with the named independent joints set and the rest zero.
fn q_of(h: &Hand, values: &[(&str, f64)]) -> Vec<f64> {
    let mut q = vec![0.0; h.model.n_dofs()];
    for (name, v) in values {
        let j = h.model.joint_index(name).unwrap();
        q[h.model.joints()[j].dof.expect("independent")] = *v;
    }
    q
}

fn tip(h: &Hand, finger: &str, q: &[f64]) -> Point3<f64> {
    let poses = h.model.forward(q).unwrap();
    let f = h.fingers.iter().find(|f| f.spec.name == finger).unwrap();
    poses[f.link] * Point3::origin()
}

fn close(a: Point3<f64>, b: [f64; 3], what: &str) {
    // The URDFs carry angles to 9 significant digits.
    assert!((a - Point3::from(b)).norm() < 1e-9, "{what}: {a:?} vs {b:?}");
}

#[test]
fn dlr_forward_kinematics_by_hand() {
    let h = hand("dlr_hand_ii");
    assert_eq!(h.model.n_dofs(), 13, "4 × 3 finger DOF + the thumb's palm DOF");
    // Straight middle finger: base at (0, 0, 0.1), length 75 + 40 + 40 mm along z.
    close(tip(&h, "middle", &q_of(&h, &[])), [0.0, 0.0, 0.255], "straight");
    // Flexion θ and medial φ (distal = φ by the 1:1 coupling): the planar chain in xz.
    let (t, p) = (0.4, 0.3);
    let q = q_of(&h, &[("middle_flexion", t), ("middle_medial", p)]);
    let x = 0.075 * t.sin() + 0.04 * (t + p).sin() + 0.04 * (t + 2.0 * p).sin();
    let z = 0.1 + 0.075 * t.cos() + 0.04 * (t + p).cos() + 0.04 * (t + 2.0 * p).cos();
    close(tip(&h, "middle", &q), [x, 0.0, z], "flexed");
    // Index: splayed −6° about x at y = −0.039; abduction adds to the splay.
    let a = 0.2;
    let q = q_of(&h, &[("index_abduction", a)]);
    let s = (-6f64).to_radians() + a;
    close(tip(&h, "index", &q), [0.0, -0.039 - 0.155 * s.sin(), 0.1 + 0.155 * s.cos()], "abducted");
    // The thumb: base at (0.02, −0.03, 0.03) pointing out of the palm (+x), knuckle 1 cm
    // further out, curling toward +z (the fingers).
    let h90 = std::f64::consts::FRAC_PI_2;
    close(tip(&h, "thumb", &q_of(&h, &[])), [0.02 + 0.165, -0.03, 0.03], "thumb straight");
    let q = q_of(&h, &[("thumb_flexion", h90)]);
    close(tip(&h, "thumb", &q), [0.03, -0.03, 0.03 + 0.155], "thumb curled toward the fingers");
    // The thumb's palm DOF turns its flexion plane about its own axis: at 90° it curls
    // across the palm, toward −y.
    let q = q_of(&h, &[("thumb_palm", h90), ("thumb_flexion", h90)]);
    close(tip(&h, "thumb", &q), [0.03, -0.03 - 0.155, 0.03], "thumb turned");
}

/// `joints_above` walks from a link to the root: each joint's child is the link below it,
/// and the last one's parent is the root.
#[test]
fn joints_above_lead_from_a_fingertip_to_the_root() {
    let h = hand("barrett_bh8_like");
    let m = &h.model;
    for f in &h.fingers {
        let joints = m.joints_above(f.link);
        let mut below = f.link;
        for &j in &joints {
            assert_eq!(m.joints()[j].child, below, "{}", f.spec.name);
            below = m.joints()[j].parent;
        }
        assert_eq!(below, m.root(), "{}", f.spec.name);
        // F1: tip, distal, proximal and spread joints (the sidecar's tip frame is fixed).
        assert!(joints.len() >= 3, "{}: {joints:?}", f.spec.name);
    }
    assert!(m.joints_above(m.root()).is_empty());
    assert!(m.joints_above(usize::MAX).is_empty(), "an index past the links has none");
}

#[test]
fn barrett_forward_kinematics_by_hand() {
    let h = hand("barrett_bh8_like");
    assert_eq!(h.model.n_dofs(), 4, "spread + 3 flexions");
    let mimics = h.model.joints().iter().filter(|j| j.mimic.is_some()).count();
    assert_eq!(mimics, 4, "spread of F2 and three distal couplings");
    // F3 flexed by θ: the distal follows by 0.3443 θ; from its knuckle at x = −0.035 the
    // finger lies flat along −x at θ = 0, stands up at 90° and curls toward +x beyond.
    for t in [0.0, 1.0, std::f64::consts::FRAC_PI_2, 2.4] {
        let q = q_of(&h, &[("f3_proximal", t)]);
        let d = 0.3443 * t;
        let x = -0.035 - 0.07 * t.cos() - 0.056 * (t + d).cos();
        let z = 0.07 * t.sin() + 0.056 * (t + d).sin();
        close(tip(&h, "thumb", &q), [x, 0.0, z], "F3");
    }
    // F1 spread by σ and flexed by θ: its knuckle turns about the spread axis at
    // (0, 0.025, 0), away from F2, and the finger with it.
    let (sigma, t) = (0.7f64, 1.2f64);
    let q = q_of(&h, &[("f1_spread", sigma), ("f1_proximal", t)]);
    let reach = 0.035 + 0.07 * t.cos() + 0.056 * (t + 0.3443 * t).cos();
    let z = 0.07 * t.sin() + 0.056 * (t + 0.3443 * t).sin();
    close(tip(&h, "finger1", &q), [reach * sigma.cos(), 0.025 + reach * sigma.sin(), z], "F1");
    // Spread by σ: F1 and F2 turn about the palm normal in opposite senses, symmetric in y.
    let q = q_of(&h, &[("f1_spread", 0.5), ("f1_proximal", 0.8), ("f2_proximal", 0.8)]);
    let (a, b) = (tip(&h, "finger1", &q), tip(&h, "finger2", &q));
    assert!((a.x - b.x).abs() < 1e-12 && (a.y + b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12, "{a:?} {b:?}");
}

#[test]
fn parallel_jaw_forward_kinematics_by_hand() {
    let h = hand("parallel_jaw");
    assert_eq!(h.model.n_dofs(), 1);
    let q = q_of(&h, &[("left_slide", 0.03)]);
    close(tip(&h, "left", &q), [0.0, 0.03, 0.04], "left");
    close(tip(&h, "right", &q), [0.0, -0.03, 0.04], "right");
    assert!(h.model.within_limits(&q, 0.0).unwrap());
    assert!(!h.model.within_limits(&[0.05], 0.0).unwrap());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, rng_seed: proptest::test_runner::RngSeed::Fixed(33), ..ProptestConfig::default() })]

    /// Updating one fingertip's chain after a move of every joint gives that fingertip
    /// exactly the pose of a full forward pass (mimic joints included), and leaves the
    /// other links alone.
    #[test]
    fn updating_a_chain_agrees_with_a_full_pass(seed in any::<u64>(), which in 0usize..3) {
        let h = hand(["dlr_hand_ii", "barrett_bh8_like", "parallel_jaw"][which]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (q0, q1) = (h.model.random_configuration(&mut rng), h.model.random_configuration(&mut rng));
        let before = h.model.forward(&q0).unwrap();
        let after = h.model.forward(&q1).unwrap();
        for f in &h.fingers {
            let mut poses = before.clone();
            h.model.update_chain(&q1, &mut poses, f.link).unwrap();
            let d = (poses[f.link].translation.vector - after[f.link].translation.vector).norm();
            let a = poses[f.link].rotation.angle_to(&after[f.link].rotation);
            prop_assert!(d < 1e-12 && a < 1e-12, "{}: {d:e} m, {a:e} rad", f.spec.name);
            let mut ancestors = vec![f.link];
            while let Some(j) = h.model.links()[*ancestors.last().unwrap()].parent_joint {
                ancestors.push(h.model.joints()[j].parent);
            }
            for l in (0..poses.len()).filter(|l| !ancestors.contains(l)) {
                prop_assert_eq!(poses[l], before[l]);
            }
        }
        let short = h.model.update_chain(&q1[1..], &mut before.clone(), 0);
        prop_assert!(matches!(short, Err(Error::JointCount { .. })), "{:?}", short);
        let outside = h.model.update_chain(&q1, &mut before.clone(), before.len());
        prop_assert!(matches!(outside, Err(Error::PoseCount { .. })), "{:?}", outside);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, rng_seed: proptest::test_runner::RngSeed::Fixed(32), ..ProptestConfig::default() })]

    /// The Jacobian against central finite differences of the forward kinematics, for
    /// every fingertip of every bundled hand.
    #[test]
    fn jacobian_matches_finite_differences(seed in any::<u64>(), which in 0usize..3) {
        let h = hand(["dlr_hand_ii", "barrett_bh8_like", "parallel_jaw"][which]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = h.model.random_configuration(&mut rng);
        for f in &h.fingers {
            let p = f.tip_point();
            let jac = h.model.jacobian(&q, f.link, &p).unwrap();
            for k in 0..q.len() {
                let e = 1e-6;
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[k] += e;
                qm[k] -= e;
                let xp = h.model.forward(&qp).unwrap()[f.link] * Point3::from(p);
                let xm = h.model.forward(&qm).unwrap()[f.link] * Point3::from(p);
                let fd = (xp - xm) / (2.0 * e);
                let col = Vector3::new(jac[(0, k)], jac[(1, k)], jac[(2, k)]);
                prop_assert!((fd - col).norm() < 1e-6, "{} dof {}: {:?} vs {:?}", f.spec.name, k, fd, col);
            }
        }
    }
}

fn bad(urdf: &str) -> Error {
    HandModel::from_urdf_str(urdf, Path::new(".")).unwrap_err()
}

const L: &str = r#"<link name="a"/><link name="b"/>"#;

#[test]
fn invalid_models_are_typed_errors() {
    let j = |body: &str| format!(r#"<robot name="r">{L}{body}</robot>"#);
    assert!(matches!(
        bad(&j(r#"<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>"#)),
        Error::UnsupportedJoint { .. }
    ));
    assert!(matches!(
        bad(&j(r#"<joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint>"#)),
        Error::UnknownLink { .. }
    ));
    let e = bad(&j(
        r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="ghost"/></joint>"#,
    ));
    assert!(matches!(e, Error::UnknownJoint { ref name, .. } if name == "ghost"), "{e}");
    assert!(matches!(
        bad(&j(
            r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>"#
        )),
        Error::ZeroAxis { .. }
    ));
    assert!(matches!(
        bad(&j(
            r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="1" upper="0" effort="1" velocity="1"/></joint>"#
        )),
        Error::BadLimits { .. }
    ));
    assert!(matches!(bad(&format!(r#"<robot name="r">{L}</robot>"#)), Error::MultipleRoots { .. }));
    assert!(matches!(bad(r#"<robot name="r"><link name="a"/><link name="a"/></robot>"#), Error::DuplicateLink { .. }));
    // A cycle: a → b → a, no root.
    let cyc = j(
        r#"<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint><joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>"#,
    );
    assert!(matches!(bad(&cyc), Error::NoRoot | Error::Cycle { .. }));
    // Mimic loop.
    let three = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="j2"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint></robot>"#;
    assert!(matches!(bad(three), Error::MimicCycle { .. }));
    // Lengths past MAX_LENGTH (a unit mix-up, or numbers near f64's range) are refused by
    // name; MAX_LENGTH itself is accepted.
    let offset = |x: f64| {
        j(&format!(
            r#"<joint name="j" type="fixed"><origin xyz="0 {x:e} 0"/><parent link="a"/><child link="b"/></joint>"#
        ))
    };
    assert!(HandModel::from_urdf_str(&offset(MAX_LENGTH), Path::new(".")).is_ok());
    for x in [1e300, -2.0 * MAX_LENGTH] {
        let e = bad(&offset(x));
        assert!(matches!(e, Error::TooLong { ref what, value } if what == "joint j origin" && value == x), "{e}");
        assert!(e.to_string().contains(&format!("{x}")), "{e}");
    }
    let travel = j(
        r#"<joint name="s" type="prismatic"><parent link="a"/><child link="b"/><limit lower="0" upper="1e9" effort="1" velocity="1"/></joint>"#,
    );
    assert!(matches!(bad(&travel), Error::TooLong { ref what, .. } if what == "joint s limit"));
    let huge_box = r#"<robot name="r"><link name="a"><collision><geometry><box size="1 1e200 1"/></geometry></collision></link><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert!(matches!(bad(huge_box), Error::TooLong { ref what, .. } if what.contains("box size")));
    // A mesh's scale is a ratio, not a length: a mesh in km scaled by 1000 is fine.
    let km = r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="x.stl" scale="1000 1000 1000"/></geometry></visual></link></robot>"#;
    assert!(HandModel::from_urdf_str(km, Path::new(".")).is_ok());
    let h = hand("parallel_jaw");
    assert!(matches!(h.model.forward(&[0.0, 1.0]), Err(Error::JointCount { expected: 1, got: 2 })));
    assert!(matches!(h.model.forward(&[f64::NAN]), Err(Error::NonFinite { .. })));
    assert!(matches!(Hand::load(hands_dir().join("nonexistent")), Err(Error::Io { .. })));
}

#[test]
fn mimic_defaults_and_package_paths() {
    // A mimic without multiplier or offset follows 1:1; package:// paths resolve in
    // the URDF's folder.
    let urdf = r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="package://hand/meshes/x.stl" scale="0.001 0.001 0.001"/></geometry></visual></link><link name="b"/><link name="c"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint></robot>"#;
    let m = HandModel::from_urdf_str(urdf, Path::new("/some/hand")).unwrap();
    assert_eq!(m.n_dofs(), 1);
    assert_eq!(m.joint_values(&[0.3]).unwrap(), vec![0.3, 0.3]);
    match &m.links()[0].visual[0].geometry {
        Geometry::Mesh { path, scale } => {
            assert_eq!(path, &PathBuf::from("/some/hand/meshes/x.stl"));
            assert_eq!(scale, &[0.001; 3]);
        }
        g => panic!("{g:?}"),
    }
}

/// Random feasible configurations, their fingertip contacts (pad normals reversed), and
/// the solver started from random joints: the fraction solved to 0.1 mm.
fn round_trip(name: &str, samples: usize) -> (usize, usize, f64) {
    let h = hand(name);
    let solver = IkSolver::new(h.clone(), IkConfig { seed: 7, ..IkConfig::default() });
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut solved, mut worst) = (0, 0.0f64);
    for _ in 0..samples {
        let q = h.model.random_configuration(&mut rng);
        let palm = nalgebra::Isometry3::new(
            Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
            Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
        );
        let contacts = h.pad_contacts(&q, &palm).unwrap();
        let assignment: Vec<usize> = (0..h.fingers.len()).collect();
        if let Ok(c) = solver.solve_assigned(&contacts, &assignment) {
            assert!(h.model.within_limits(&c.joints, 1e-9).unwrap());
            worst = worst.max(c.position_residual);
            solved += 1;
        }
    }
    (solved, samples, worst)
}

#[test]
fn ik_round_trip_on_the_bundled_hands() {
    for name in ["parallel_jaw", "barrett_bh8_like", "dlr_hand_ii"] {
        let (solved, n, worst) = round_trip(name, 1000);
        println!("{name}: {solved} of {n} solved, worst residual {:.3} mm", worst * 1e3);
        assert!(solved as f64 >= 0.99 * n as f64, "{name}: {solved} of {n}");
        assert!(worst <= 1e-4);
    }
}

#[test]
fn unreachable_contacts_are_rejected() {
    use grasp::{Contact, Grasp, HandConfigurator, Rejection};
    let solver = IkSolver::new(hand("dlr_hand_ii"), IkConfig::default());
    // Four contacts 1 m apart: beyond the gripper constraints.
    let far =
        Grasp::new((0..4).map(|i| Contact::new([i as f64, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap()).collect()).unwrap();
    assert!(matches!(solver.configure(&far), Err(Rejection::Constraint { .. })));
    // Within the constraints but a sphere of 17 cm diameter: more than the hand can span
    // with pads facing inward, so the solver gives up within its iteration bound.
    let r = 0.085;
    let dirs = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
    let big = Grasp::new(
        dirs.iter()
            .map(|d| {
                let s = r / 3f64.sqrt();
                Contact::new(d.map(|x| x * s), *d).unwrap()
            })
            .collect(),
    )
    .unwrap();
    let e = solver.configure(&big).unwrap_err();
    assert!(matches!(e, Rejection::Unreachable { .. }), "{e}");
    assert!(e.to_string().contains("no IK solution"), "{e}");
    // Too many contacts for the fingers.
    let jaw = IkSolver::new(hand("parallel_jaw"), IkConfig::default());
    let three =
        Grasp::new((0..3).map(|i| Contact::new([0.0, 0.01 * i as f64, 0.0], [0.0, 1.0, 0.0]).unwrap()).collect())
            .unwrap();
    assert!(matches!(jaw.configure(&three), Err(Rejection::FingerCount { contacts: 3, fingers: 2 })));
}

#[test]
fn rounded_tips_touch_anywhere_within_their_cone() {
    use grasp::Contact;
    let h = hand("dlr_hand_ii");
    let finger = &h.fingers[1];
    let Tip::Rounded { center, radius, normal, cone } = finger.spec.tip else { panic!("DLR tips are rounded") };
    let q = q_of(&h, &[("index_flexion", 0.4), ("index_medial", 0.5)]);
    let palm = nalgebra::Isometry3::new(Vector3::new(0.01, -0.02, 0.03), Vector3::new(0.3, -0.2, 0.1));
    let poses = h.model.forward(&q).unwrap();
    let link = palm * poses[finger.link];
    let c = link * Point3::from(center);
    let axis = link.rotation * Vector3::from(normal).normalize();
    // The contact the sidecar names: on the sphere, on the cone axis.
    let on_axis = &h.pad_contacts(&q, &palm).unwrap()[1];
    assert!((on_axis.point() - (c + axis * radius)).norm() < 1e-12);
    assert!((on_axis.normal().into_inner() + axis).norm() < 1e-12);
    let (miss, angle) = finger.miss(&poses, &palm, on_axis);
    assert!(miss < 1e-12 && angle < 1e-6, "{miss} {angle}");
    // A point of the sphere 30° off the axis touches with a miss of 0 and an angle of 30°;
    // the same point with the axis' normal misses by the chord between the two points.
    let side = axis.cross(&Vector3::x()).normalize();
    let d = nalgebra::UnitQuaternion::from_scaled_axis(side * 30f64.to_radians()) * axis;
    let off = Contact::new((c + d * radius).coords.into(), (-d).into()).unwrap();
    let (miss, angle) = finger.miss(&poses, &palm, &off);
    assert!(miss < 1e-12 && (angle - 30f64.to_radians()).abs() < 1e-9, "{miss} {angle}");
    assert!(30f64.to_radians() < cone);
    let askew = Contact::new((c + d * radius).coords.into(), (-axis).into()).unwrap();
    let chord = 2.0 * radius * 15f64.to_radians().sin();
    assert!((finger.miss(&poses, &palm, &askew).0 - chord).abs() < 1e-12);
    // A cone beyond a quarter turn is refused, naming the value.
    let text = std::fs::read_to_string(hands_dir().join("dlr_hand_ii/hand.toml")).unwrap();
    let mut sidecar: Sidecar = toml::from_str(&text).unwrap();
    sidecar.fingers[0].tip = Tip::Rounded { center, radius, normal, cone: 2.0 };
    let e = Hand::new(h.model.clone(), sidecar.clone(), ".".into()).unwrap_err();
    assert!(e.to_string().contains("cone 2"), "{e}");
    // So are tip centres and radii past MAX_LENGTH.
    for (c, r) in [([0.0, 0.0, 1e300], radius), (center, 1e3)] {
        sidecar.fingers[0].tip = Tip::Rounded { center: c, radius: r, normal, cone: 0.5 };
        let e = Hand::new(h.model.clone(), sidecar.clone(), ".".into()).unwrap_err();
        assert!(matches!(e, Error::TooLong { .. }) && e.to_string().contains("finger"), "{e}");
    }
}

/// A random configuration and palm pose of `h` (every finger with a direction), and a
/// contact for each finger that its tip makes there but for the normal: the inward
/// normal is `tilt` (rad) off the tip's direction about a random side, and a round tip
/// touches at the point of its sphere along that normal.
fn tilted_contacts(
    h: &Hand,
    rng: &mut ChaCha8Rng,
    tilt: f64,
) -> (Vec<f64>, nalgebra::Isometry3<f64>, Vec<grasp::Contact>) {
    let q = h.model.random_configuration(rng);
    let palm = nalgebra::Isometry3::new(Vector3::zeros(), Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)));
    let poses = h.model.forward(&q).unwrap();
    let contacts = h
        .fingers
        .iter()
        .map(|f| {
            let link = palm * poses[f.link];
            let axis = link.rotation * f.direction().unwrap();
            let side = nalgebra::UnitQuaternion::from_scaled_axis(axis * rng.random_range(0.0..6.3))
                * axis.cross(&Vector3::new(0.3, -0.5, 0.8)).normalize();
            let d = nalgebra::UnitQuaternion::from_scaled_axis(side * tilt) * axis;
            let p = link * Point3::from(f.tip_point()) + d * f.tip_offset();
            grasp::Contact::new(p.coords.into(), (-d).into()).unwrap()
        })
        .collect();
    (q, palm, contacts)
}

#[test]
fn ik_uses_the_whole_cone_of_a_rounded_tip() {
    // Contacts of random configurations moved to a point of each tip's sphere 35° off its
    // cone axis (inside the 45° cone, beyond the 15° that a flat pad allows): solved, with
    // every tip within its cone.
    let h = hand("dlr_hand_ii");
    let solver = IkSolver::new(h.clone(), IkConfig { seed: 3, ..IkConfig::default() });
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut solved, n) = (0, 100);
    for _ in 0..n {
        let (_, _, contacts) = tilted_contacts(&h, &mut rng, 35f64.to_radians());
        let assignment: Vec<usize> = (0..h.fingers.len()).collect();
        if let Ok(c) = solver.solve_assigned(&contacts, &assignment) {
            let poses = h.model.forward(&c.joints).unwrap();
            for (contact, f) in contacts.iter().zip(&h.fingers) {
                let (miss, angle) = f.miss(&poses, &c.object_from_palm, contact);
                assert!(miss <= 1e-4 && angle <= f.cone(0.0) + 1e-9, "{miss} m, {}°", angle.to_degrees());
            }
            solved += 1;
        }
    }
    println!("{solved} of {n} solved with every contact 35° off its cone axis");
    assert!(solved >= 95, "{solved} of {n}");
}

#[test]
fn sliding_turns_one_joint_fingers_onto_their_contact_planes() {
    // The Barrett-like hand (one joint per finger) with each pad on its contact but the
    // contact's normal 18° off the pad's: the IK, which keeps the contacts where they
    // are, has to turn pads it cannot turn in place; sliding may move the tips along
    // the contacts' tangent planes, and lands every tip on its plane, facing it within
    // the tolerance.
    let h = hand("barrett_bh8_like");
    let config = IkConfig::default();
    let solver = IkSolver::new(h.clone(), config);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let assignment: Vec<usize> = (0..h.fingers.len()).collect();
    let (mut slid, mut pinned, n) = (0, 0, 100);
    for _ in 0..n {
        let (q, palm, contacts) = tilted_contacts(&h, &mut rng, 18f64.to_radians());
        let hint = grasp::HandConfiguration {
            object_from_palm: palm,
            joints: q,
            assignment: assignment.clone(),
            position_residual: 0.0,
            normal_residual: 18f64.to_radians(),
        };
        if let Some(c) = solver.slide(&contacts, &hint) {
            let poses = h.model.forward(&c.joints).unwrap();
            for (contact, f) in contacts.iter().zip(&h.fingers) {
                let at = c.object_from_palm * f.tip_in_root(&poses);
                let off_plane = contact.normal().dot(&(at - contact.point()));
                let angle = f.miss(&poses, &c.object_from_palm, contact).1;
                assert!(off_plane.abs() <= config.position_tolerance, "{off_plane} m off the plane");
                assert!(angle <= config.normal_tolerance + 1e-12, "{}°", angle.to_degrees());
            }
            slid += 1;
        }
        if grasp::HandConfigurator::configure_near(&solver, &grasp::Grasp::new(contacts).unwrap(), &hint).is_ok() {
            pinned += 1;
        }
    }
    println!("{slid} of {n} slid onto their planes; {pinned} solved with the contacts pinned");
    assert!(slid >= 15 && slid > 3 * pinned, "{slid} slid, {pinned} pinned, of {n}");
}

/// A parallel jaw's two pads lie on one line with their normals, so fitting them to
/// their contacts leaves the palm's turn about that line free. From a hint (the pose the
/// contacts came from, its joints a little off), the IK keeps the hint's turn: turned
/// anywhere about the line, the palm may swing into the object the hint kept it clear
/// of. Without the preference, most solutions here turned by tens of degrees.
#[test]
fn a_jaw_solved_near_a_hint_keeps_its_turn_about_the_pads() {
    use grasp::{Grasp, HandConfiguration, HandConfigurator};
    let h = hand("parallel_jaw");
    let solver = IkSolver::new(h.clone(), IkConfig { seed: 3, ..IkConfig::default() });
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut solved = 0;
    for _ in 0..100 {
        let q = h.model.random_configuration(&mut rng);
        let palm = nalgebra::Isometry3::new(
            Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
            Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
        );
        let grasp = Grasp::new(h.pad_contacts(&q, &palm).unwrap()).unwrap();
        let joints: Vec<f64> = q.iter().map(|x| (x + rng.random_range(-0.003..0.003)).clamp(0.0, 0.04)).collect();
        let hint = HandConfiguration {
            object_from_palm: palm,
            joints,
            assignment: vec![0, 1],
            position_residual: 0.0,
            normal_residual: 0.0,
        };
        let Ok(c) = solver.configure_near(&grasp, &hint) else { continue };
        solved += 1;
        let turn = (palm.rotation.inverse() * c.object_from_palm.rotation).angle();
        assert!(turn < 2f64.to_radians(), "the palm turned by {:.1}°", turn.to_degrees());
    }
    assert!(solved >= 95, "{solved} of 100");
}

/// A sidecar's `torsion` (soft fingertips) defaults to 0, is read in m, and a negative,
/// non-finite or absurdly long one is refused, naming it.
#[test]
fn a_sidecars_torsion_is_checked() {
    let h = hand("dlr_hand_ii");
    assert_eq!(h.torsion, 0.0);
    assert_eq!(hand("parallel_jaw").torsion, 0.002);
    let text = std::fs::read_to_string(hands_dir().join("dlr_hand_ii/hand.toml")).unwrap();
    let sidecar: Sidecar = toml::from_str(&text).unwrap();
    for bad in [-1e-3, f64::NAN, f64::INFINITY, 1e3] {
        let s = Sidecar { torsion: bad, ..sidecar.clone() };
        let e = Hand::new(h.model.clone(), s, ".".into()).unwrap_err();
        assert!(e.to_string().contains("torsion"), "{bad}: {e}");
    }
    let soft = Hand::new(h.model.clone(), Sidecar { torsion: 0.004, ..sidecar }, ".".into()).unwrap();
    assert_eq!(soft.torsion, 0.004);
}

/// URDF geometry must have positive finite sizes up to [`MAX_LENGTH`] (that bound
/// included), and a mesh's scale a positive finite ratio; a bad one is refused, naming
/// the link, what is wrong and the value.
#[test]
fn link_geometry_is_checked_by_name_and_value() {
    let link = |geometry: &str| {
        format!(
            r#"<robot name="r"><link name="pad"><collision><geometry>{geometry}</geometry></collision></link></robot>"#
        )
    };
    for (geometry, what, value) in [
        (r#"<sphere radius="0"/>"#, "radius", 0.0),
        (r#"<sphere radius="-0.01"/>"#, "radius", -0.01),
        (r#"<cylinder radius="0.01" length="0"/>"#, "length", 0.0),
        (r#"<box size="0.01 -1 0.01"/>"#, "box size", -1.0),
        (r#"<mesh filename="x.stl" scale="1 0 1"/>"#, "mesh scale", 0.0),
        (r#"<mesh filename="x.stl" scale="1 -2 1"/>"#, "mesh scale", -2.0),
    ] {
        let e = bad(&link(geometry));
        assert!(
            matches!(&e, Error::BadGeometry { link, what: w, value: v } if link == "pad" && w == what && *v == value),
            "{geometry}: {e}"
        );
    }
    for geometry in
        [r#"<sphere radius="NaN"/>"#, r#"<sphere radius="inf"/>"#, r#"<mesh filename="x.stl" scale="1 NaN 1"/>"#]
    {
        let e = bad(&link(geometry));
        assert!(matches!(&e, Error::BadGeometry { link, .. } if link == "pad"), "{geometry}: {e}");
    }
    let big = format!("{MAX_LENGTH:e}");
    let m = HandModel::from_urdf_str(&link(&format!(r#"<box size="{big} 1 1"/>"#)), Path::new(".")).unwrap();
    assert_eq!(m.links()[0].collision[0].geometry, Geometry::Box { size: [MAX_LENGTH, 1.0, 1.0] });
    let e = bad(&link(&format!(r#"<capsule radius="0.01" length="{:e}"/>"#, 2.0 * MAX_LENGTH)));
    assert!(matches!(&e, Error::TooLong { what, .. } if what == r#"link "pad": length"#), "{e}");
}

/// A continuous joint has no limits whatever its `<limit>` says, and its random values
/// spread over [−π, π); a fixed joint has none either, even with a `<limit>` that would be
/// bad on a moving joint, and keeps a unit axis even when its file gives `0 0 0`.
#[test]
fn joint_kinds_take_their_own_limits_and_axes() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/><limit lower="0" upper="0" effort="1" velocity="1"/></joint>
      <joint name="weld" type="fixed"><parent link="b"/><child link="c"/><axis xyz="0 0 0"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>
      <joint name="glue" type="fixed"><parent link="c"/><child link="d"/><axis xyz="0 3 0"/></joint></robot>"#;
    let m = HandModel::from_urdf_str(urdf, Path::new(".")).unwrap();
    let [spin, weld, glue] = [0, 1, 2].map(|i| &m.joints()[i]);
    assert_eq!((spin.kind, spin.lower, spin.upper), (JointKind::Continuous, f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(spin.axis.into_inner(), Vector3::z());
    assert_eq!((weld.kind, weld.lower, weld.upper), (JointKind::Fixed, 0.0, 0.0));
    assert_eq!(weld.axis.into_inner(), Vector3::x());
    assert_eq!(glue.axis.into_inner(), Vector3::y());
    assert_eq!(m.limits(), vec![(f64::NEG_INFINITY, f64::INFINITY)]);
    assert!(m.within_limits(&[100.0], 0.0).unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let draws: Vec<f64> = (0..2000).map(|_| m.random_configuration(&mut rng)[0]).collect();
    let pi = std::f64::consts::PI;
    assert!(draws.iter().all(|&x| (-pi..pi).contains(&x)), "{draws:?}");
    let (lo, hi) = draws.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo < -0.99 * pi && hi > 0.99 * pi, "[{lo}, {hi}]");
}

/// The root is the link no joint has as child, wherever the file lists it; the leaves
/// are the links no joint has as parent.
#[test]
fn the_root_and_the_leaves_come_from_the_joints() {
    let urdf = r#"<robot name="r"><link name="tip1"/><link name="mid"/><link name="palm"/><link name="tip2"/>
      <joint name="j1" type="fixed"><parent link="mid"/><child link="tip1"/></joint>
      <joint name="j0" type="fixed"><parent link="palm"/><child link="mid"/></joint>
      <joint name="j2" type="fixed"><parent link="palm"/><child link="tip2"/></joint></robot>"#;
    let m = HandModel::from_urdf_str(urdf, Path::new(".")).unwrap();
    let name = |l: usize| m.links()[l].name.as_str();
    assert_eq!(name(m.root()), "palm");
    assert_eq!(m.leaf_links().into_iter().map(name).collect::<Vec<_>>(), ["tip1", "tip2"]);
}

/// A mimic joint's value is `multiplier · q + offset`, through a chain of mimics too,
/// in the joint values, the limits check and the forward kinematics.
#[test]
fn a_mimic_applies_its_multiplier_and_offset() {
    let urdf = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="drive" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="follow" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><mimic joint="drive" multiplier="0.02" offset="0.03"/></joint>
      <joint name="next" type="prismatic"><parent link="c"/><child link="d"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/><mimic joint="follow" multiplier="-2" offset="0.1"/></joint></robot>"#;
    let m = HandModel::from_urdf_str(urdf, Path::new(".")).unwrap();
    let v = m.joint_values(&[0.5]).unwrap();
    let follow = 0.02 * 0.5 + 0.03;
    let next = -2.0 * follow + 0.1;
    assert!((v[1] - follow).abs() < 1e-15 && (v[2] - next).abs() < 1e-15, "{v:?}");
    // The drive turns the slides about z: d lies at follow + next along b's x axis.
    let poses = m.forward(&[0.5]).unwrap();
    let expected = (follow + next) * Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.0);
    assert!((poses[3].translation.vector - expected).norm() < 1e-15, "{:?}", poses[3].translation);
    // At q = 1 `follow` is 0.05 and `next` is 0: within limits; at q = −1, `follow` is
    // 0.01 and `next` 0.08; at q = 1.5 (beyond the drive) not.
    assert!(m.within_limits(&[1.0], 1e-12).unwrap() && m.within_limits(&[-1.0], 1e-12).unwrap());
    assert!(!m.within_limits(&[1.5], 1e-12).unwrap());
}

/// The span is the largest fingertip distance over the configurations drawn: for the
/// parallel jaw, whose pads are `2q` apart at slide `q`, twice the largest slide drawn
/// from the same generator, and at most its 80 mm opening.
#[test]
fn the_span_is_the_widest_pair_of_tips_drawn() {
    let h = hand("parallel_jaw");
    let rng = ChaCha8Rng::seed_from_u64(9);
    let span = h.span(&mut rng.clone(), 50);
    let mut same = rng;
    let widest = (0..50).map(|_| h.model.random_configuration(&mut same)[0]).fold(0.0, f64::max);
    assert!((span - 2.0 * widest).abs() < 1e-15, "{span} against 2 × {widest}");
    assert!(span > 0.07 && span <= 0.08, "{span}");
    assert_eq!(h.span(&mut ChaCha8Rng::seed_from_u64(9), 0), 0.0);
}

/// A finger's `max_force` must be positive and finite; a sidecar writes `torsion` only
/// when it is not 0, and reads back what it wrote.
#[test]
fn a_sidecar_checks_its_forces_and_writes_what_it_read() {
    let h = hand("parallel_jaw");
    let text = std::fs::read_to_string(hands_dir().join("parallel_jaw/hand.toml")).unwrap();
    let sidecar: Sidecar = toml::from_str(&text).unwrap();
    for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        let mut s = sidecar.clone();
        s.fingers[1].max_force = bad;
        let e = Hand::new(h.model.clone(), s, ".".into()).unwrap_err();
        assert!(e.to_string().contains(&format!("finger right max_force must be positive, got {bad}")), "{e}");
    }
    for torsion in [0.0, 0.002] {
        let s = Sidecar { torsion, ..sidecar.clone() };
        let written = toml::to_string(&s).unwrap();
        assert_eq!(written.contains("torsion"), torsion != 0.0, "{written}");
        assert_eq!(toml::from_str::<Sidecar>(&written).unwrap(), s);
    }
}
