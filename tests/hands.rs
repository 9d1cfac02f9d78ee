//! The bundled hands through `grasp hand`.

use cli::{HandInfo, LoadedHand, parse_joints};

fn hand_path(name: &str) -> String {
    tests::workspace_root().join("hands").join(name).to_str().unwrap().to_string()
}

#[test]
fn bundled_hands_load_with_sidecars() {
    for (name, dofs, fingers) in [("dlr_hand_ii", 13, 4), ("barrett_bh8_like", 4, 3), ("parallel_jaw", 1, 2)] {
        let h = LoadedHand::load(&hand_path(name)).unwrap();
        let info = HandInfo::new(&h);
        assert_eq!(info.dofs, dofs, "{name}");
        assert_eq!(info.fingertips.len(), fingers, "{name}");
        assert_eq!(info.fingertips.iter().filter(|f| f.2).count(), 1, "{name}: one thumb");
        assert!(info.warnings.is_empty(), "{name}: {:?}", info.warnings);
        assert!(info.text().contains("DOF"));
        // Each limited joint's line shows its range.
        let text = info.text();
        let limited: Vec<_> = info.joints.iter().filter_map(|j| j.lower.zip(j.upper).map(|r| (&j.name, r))).collect();
        assert!(!limited.is_empty(), "{name}");
        for (joint, (lo, hi)) in limited {
            let line = text.lines().find(|l| l.trim_start().starts_with(&format!("joint {joint} "))).unwrap();
            assert!(line.contains(&format!(" [{lo:.4}, {hi:.4}]")), "{name}: {line}");
        }
    }
}

/// The bundled parallel jaw's soft pads are shown; the same sidecar with point contacts
/// (no `torsion`) is warned about, since two point contacts can never hold an object.
#[test]
fn hand_info_shows_soft_pads_and_warns_of_two_point_contacts() {
    let info = HandInfo::new(&LoadedHand::load(&hand_path("parallel_jaw")).unwrap());
    assert_eq!(info.torsion, 0.002);
    assert!(info.text().contains("soft fingertips: torsional friction 2.0 mm"), "{}", info.text());
    let dir = std::env::temp_dir().join(format!("grasp-point-jaw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bundled = tests::workspace_root().join("hands/parallel_jaw");
    let text = std::fs::read_to_string(bundled.join("hand.toml")).unwrap();
    let point: String = text.lines().filter(|l| !l.starts_with("torsion")).map(|l| format!("{l}\n")).collect();
    let urdf = bundled.join("parallel_jaw.urdf");
    std::fs::write(
        dir.join("hand.toml"),
        point.replace("\"parallel_jaw.urdf\"", &format!("{:?}", urdf.display().to_string())),
    )
    .unwrap();
    let info = HandInfo::new(&LoadedHand::load(dir.to_str().unwrap()).unwrap());
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(info.torsion, 0.0);
    assert!(!info.text().contains("soft fingertips"));
    assert_eq!(info.warnings.len(), 1, "{:?}", info.warnings);
    assert!(info.warnings[0].contains("two fingers with point contacts") && info.warnings[0].contains("torsion"));
}

#[test]
fn joint_arguments() {
    let h = LoadedHand::load(&hand_path("barrett_bh8_like")).unwrap();
    let q = parse_joints(&h.model, "f1_spread=0.5, f3_proximal=1").unwrap();
    assert_eq!(q.iter().filter(|&&x| x != 0.0).count(), 2);
    assert_eq!(parse_joints(&h.model, "0.1,0.2,0.3,0.4").unwrap(), vec![0.1, 0.2, 0.3, 0.4]);
    assert!(parse_joints(&h.model, "0.1,0.2").unwrap_err().to_string().contains("2 values for 4 DOF"));
    assert!(parse_joints(&h.model, "f1_distal=0.1").unwrap_err().to_string().contains("not an independent joint"));
    assert!(parse_joints(&h.model, "nonsense=1").unwrap_err().to_string().contains("nonsense"));
    assert!(parse_joints(&h.model, "f1_spread=x").unwrap_err().to_string().contains("not a number"));
}

#[test]
fn a_bare_urdf_names_its_leaf_links() {
    let path = tests::workspace_root().join("hands/parallel_jaw/parallel_jaw.urdf");
    let h = LoadedHand::load(path.to_str().unwrap()).unwrap();
    let info = HandInfo::new(&h);
    assert!(info.fingertips.is_empty());
    assert_eq!(info.leaf_links, ["left_pad", "right_pad"]);
    assert!(info.warnings.iter().any(|w| w.contains("sidecar")));
}

/// `hand info` gives where each fingertip link's finger ends (its collision geometry's
/// farthest point from the nearest movable joint) and warns when a spherical or rounded
/// tip lies far from that end, as a tip left at a URDF link's frame (the joint) does.
#[test]
fn a_sphere_tip_far_from_its_fingers_end_is_warned() {
    let dlr = tests::workspace_root().join("hands/dlr_hand_ii");
    let toml = std::fs::read_to_string(dlr.join("hand.toml")).unwrap();
    let rounded = r#"tip = { kind = "rounded", center = [0, 0, -0.009], radius = 0.009, normal = [1, 0, 1], cone = 0.7853981634 }"#;
    assert_eq!(toml.matches(rounded).count(), 4, "the DLR sidecar's tips changed");
    let write = |centre_z: f64| {
        let tip = format!(r#"tip = {{ kind = "sphere", center = [0, 0, {centre_z}], radius = 0.009 }}"#);
        write_sidecar(&format!("far-end-{centre_z}"), &toml.replace(rounded, &tip), &dlr.join("dlr_hand_ii.urdf"))
    };
    // The DLR's distal capsules end at the tip frames.
    let at_end = write(-0.009);
    let info = HandInfo::new(&LoadedHand::load(at_end.to_str().unwrap()).unwrap());
    assert_eq!(info.far_ends.len(), 4);
    for (link, end) in &info.far_ends {
        assert!(nalgebra::Vector3::from(*end).norm() < 1e-9, "{link}: {end:?}");
    }
    assert!(info.warnings.is_empty(), "{:?}", info.warnings);
    // 50 mm back along the finger: 41 mm from the end beyond the radius, over the slack.
    let back = write(-0.05);
    let info = HandInfo::new(&LoadedHand::load(back.to_str().unwrap()).unwrap());
    assert_eq!(info.warnings.len(), 4, "{:?}", info.warnings);
    assert!(info.warnings[0].contains("finger thumb") && info.warnings[0].contains("50 mm from the far end"));
    assert!(info.text().contains("thumb_tip ends at [0.0, 0.0, 0.0] mm"), "{}", info.text());
    for dir in [at_end, back] {
        std::fs::remove_dir_all(dir).ok();
    }
}

/// Writes `text` as `hand.toml` in a fresh temporary folder named after `tag`, with its
/// `urdf = "…"` line pointing at `urdf`.
fn write_sidecar(tag: &str, text: &str, urdf: &std::path::Path) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hands-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let name = urdf.file_name().unwrap().to_str().unwrap();
    let text = text.replace(&format!("urdf = {name:?}"), &format!("urdf = {:?}", urdf.display().to_string()));
    std::fs::write(dir.join("hand.toml"), text).unwrap();
    dir
}

/// `grasp hand sidecar` drafts the DLR Hand II's sidecar from its URDF alone: the thumb,
/// and spheres of the distal capsules' radius one radius short of the finger ends, which
/// is where the hand-written sidecar's rounded tips have their centres.
#[test]
fn a_drafted_sidecar_finds_the_dlr_thumb_and_fingertips() {
    let urdf = tests::workspace_root().join("hands/dlr_hand_ii/dlr_hand_ii.urdf");
    let model = hand_kinematics::HandModel::from_urdf_file(&urdf).unwrap();
    let draft = cli::draft_sidecar(&model, "dlr_hand_ii.urdf").unwrap();
    let dir = write_sidecar("draft-dlr", &draft, &urdf);
    let hand = hand_kinematics::Hand::load(dir.join("hand.toml")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let written = hand_kinematics::Hand::load(tests::workspace_root().join("hands/dlr_hand_ii/hand.toml")).unwrap();
    assert_eq!(hand.fingers.len(), 4);
    let thumb: Vec<&str> = hand.fingers.iter().filter(|f| f.spec.thumb).map(|f| f.spec.tip_link.as_str()).collect();
    assert_eq!(thumb, ["thumb_tip"]);
    for f in &hand.fingers {
        let hand_written = written.fingers.iter().find(|w| w.spec.tip_link == f.spec.tip_link).unwrap();
        let hand_kinematics::Tip::Sphere { center, radius } = f.spec.tip else { panic!("{:?}", f.spec.tip) };
        assert!((nalgebra::Vector3::from(center) - hand_written.tip_point()).norm() < 1e-6, "{center:?}");
        assert!((radius - hand_written.tip_offset()).abs() < 1e-6, "{radius}");
    }
    assert!((hand.constraints.min_contact_distance - 0.018).abs() < 1e-6);
    assert!(hand.constraints.max_contact_distance > 0.1);
}

/// A two-finger URDF is drafted as a parallel jaw: two pads on the fingers' inner
/// faces, facing each other as the hand-written sidecar's do, soft (`DRAFT_TORSION`),
/// closing on any thickness; the draft plans on the cube. A bar that moves with the left
/// finger (a mimic joint along the same axis, as a four-bar's inner knuckle moves with
/// its finger) is a linkage bar pinned to that finger, not a third finger.
#[test]
fn a_drafted_two_finger_sidecar_is_a_soft_parallel_jaw() {
    let root = tests::workspace_root();
    let urdf = root.join("hands/parallel_jaw/parallel_jaw.urdf");
    let written = hand_kinematics::Hand::load(root.join("hands/parallel_jaw/hand.toml")).unwrap();
    let text = std::fs::read_to_string(&urdf).unwrap();
    let bar = r#"  <joint name="bar_slide" type="prismatic">
    <parent link="base"/>
    <child link="bar"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="30" velocity="1"/>
    <mimic joint="left_slide" multiplier="1" offset="0"/>
  </joint>
  <link name="bar">
    <collision>
      <origin xyz="0 0.015 0.01" rpy="0 0 0"/>
      <geometry><box size="0.004 0.01 0.02"/></geometry>
    </collision>
  </link>
</robot>"#;
    for (tag, urdf_text) in [("plain", text.clone()), ("bar", text.replace("</robot>", bar))] {
        let model = hand_kinematics::HandModel::from_urdf_str(&urdf_text, urdf.parent().unwrap()).unwrap();
        let draft = cli::draft_sidecar(&model, "parallel_jaw.urdf").unwrap();
        assert_eq!(draft.contains("Not fingers: bar"), tag == "bar", "{draft}");
        let dir = write_sidecar(&format!("draft-jaw-{tag}"), &draft, &urdf);
        let hand = hand_kinematics::Hand::load(dir.join("hand.toml")).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(hand.fingers.len(), 2, "{tag}");
        assert_eq!(hand.torsion, cli::DRAFT_TORSION);
        assert_eq!(hand.constraints.min_contact_distance, 0.0);
        for f in &hand.fingers {
            let w = written.fingers.iter().find(|w| w.spec.tip_link == f.spec.tip_link).unwrap();
            let hand_kinematics::Tip::Pad { point, .. } = f.spec.tip else { panic!("{:?}", f.spec.tip) };
            assert!((f.direction().unwrap() - w.direction().unwrap()).norm() < 1e-3, "{:?}", f.spec.tip);
            // On the finger's inner face (the hand-written pad's plane), near its end.
            assert!((point[1] - w.tip_point().y).abs() < 1e-9, "{point:?}");
            assert!(point[2] > 0.0 && point[2] < 0.01, "{point:?}");
        }
    }
    // The plain draft plans on the cube.
    let model = hand_kinematics::HandModel::from_urdf_file(&urdf).unwrap();
    let dir = write_sidecar("draft-jaw-plan", &cli::draft_sidecar(&model, "parallel_jaw.urdf").unwrap(), &urdf);
    let setup = planner::Setup::load(&dir, &root.join("objects/cube.obj"), planner::SetupOptions::default()).unwrap();
    let config = planner::PlanConfig { grasps: 1, max_candidates: 200, ..planner::PlanConfig::default() };
    let plan = setup.planner().unwrap().plan(&config).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(plan.diagnosis().is_none(), "{:?}", plan.diagnosis());
}

#[test]
fn a_urdf_without_fingers_gets_no_draft() {
    let urdf = r#"<robot name="block"><link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>"#;
    let model = hand_kinematics::HandModel::from_urdf_str(urdf, std::path::Path::new(".")).unwrap();
    let e = cli::draft_sidecar(&model, "block.urdf").unwrap_err();
    assert!(e.to_string().contains("robot block") && e.to_string().contains("movable joint"), "{e}");
}

/// `grasp hand` finds the one URDF in a folder, whatever else is there, and refuses a
/// folder with none or two.
#[test]
fn the_urdf_of_a_folder_is_its_only_urdf() {
    let dlr = cli::urdf_path(&hand_path("dlr_hand_ii")).unwrap();
    assert_eq!(dlr.file_name().unwrap(), "dlr_hand_ii.urdf");
    let dir = std::env::temp_dir().join(format!("grasp-urdf-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "").unwrap();
    let e = cli::urdf_path(dir.to_str().unwrap()).unwrap_err();
    assert!(matches!(e, cli::HandError::NoUrdf { found: 0, .. }), "{e}");
    std::fs::write(dir.join("a.urdf"), "").unwrap();
    assert_eq!(cli::urdf_path(dir.to_str().unwrap()).unwrap(), dir.join("a.urdf"));
    std::fs::write(dir.join("b.urdf"), "").unwrap();
    let e = cli::urdf_path(dir.to_str().unwrap()).unwrap_err();
    assert!(matches!(e, cli::HandError::NoUrdf { found: 2, .. }), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The points of a collision shape: a box's eight corners, a cylinder's and a capsule's
/// ends on the axis (the capsule's a radius further out) and rims, and a mesh's vertices
/// scaled per axis, each placed by the shape's origin.
#[test]
fn shape_points_span_each_primitive() {
    use hand_kinematics::{Geometry, Shape};
    let at = |geometry| Shape { origin: nalgebra::Isometry3::translation(1.0, 0.0, 0.0), geometry };
    let bounds = |points: Vec<nalgebra::Point3<f64>>| {
        let lo = points.iter().fold(nalgebra::Vector3::repeat(f64::INFINITY), |m, p| m.inf(&p.coords));
        let hi = points.iter().fold(nalgebra::Vector3::repeat(f64::NEG_INFINITY), |m, p| m.sup(&p.coords));
        (lo, hi)
    };
    let close = |a: nalgebra::Vector3<f64>, b: [f64; 3]| (a - nalgebra::Vector3::from(b)).norm() < 1e-12;
    let corners = cli::shape_points(&at(Geometry::Box { size: [0.02, 0.04, 0.06] })).unwrap();
    assert_eq!(corners.len(), 8);
    let (lo, hi) = bounds(corners.clone());
    assert!(close(lo, [0.99, -0.02, -0.03]) && close(hi, [1.01, 0.02, 0.03]), "{lo} {hi}");
    let distinct: std::collections::HashSet<[u64; 3]> =
        corners.iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect();
    assert_eq!(distinct.len(), 8);
    let (lo, hi) = bounds(cli::shape_points(&at(Geometry::Cylinder { radius: 0.01, length: 0.04 })).unwrap());
    assert!(close(lo, [0.99, -0.01, -0.02]) && close(hi, [1.01, 0.01, 0.02]), "{lo} {hi}");
    let (lo, hi) = bounds(cli::shape_points(&at(Geometry::Capsule { radius: 0.01, length: 0.04 })).unwrap());
    assert!(close(lo, [0.99, -0.01, -0.03]) && close(hi, [1.01, 0.01, 0.03]), "{lo} {hi}");
    // A mesh's vertices, each axis scaled: the 60 mm cube standing on z = 0.
    let path = tests::workspace_root().join("objects/cube.obj");
    let (lo, hi) = bounds(cli::shape_points(&at(Geometry::Mesh { path, scale: [2.0, 3.0, 4.0] })).unwrap());
    assert!(close(lo, [0.94, -0.09, 0.0]) && close(hi, [1.06, 0.09, 0.24]), "{lo} {hi}");
}

/// A drafted fingertip sphere has half the thickness of the finger's end: here box
/// fingers of 20 × 12 mm, each rolled about its own axis by another angle, with a thin
/// rod on the axis 2 mm beyond the box, so that the finger's far end is on its axis. The
/// section's principal axes are the box's at any roll, so every tip is a sphere of
/// radius 6 mm, centred on the axis one radius short of the end. A leaf fixed to the palm
/// (a camera) is no finger.
#[test]
fn a_drafted_tip_is_as_thick_as_its_finger_at_any_roll() {
    let (a, b, length, beyond) = (0.020, 0.012, 0.06, 0.002);
    let rolls = [0.5, 1.1, 1.9];
    let fingers: String = rolls
        .iter()
        .enumerate()
        .map(|(i, roll)| {
            let y = 0.04 * i as f64 - 0.04;
            let rod = length + beyond;
            format!(
                r#"<joint name="flex{i}" type="revolute"><parent link="base"/><child link="finger{i}"/>
  <origin xyz="0 {y} 0.02" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
<link name="finger{i}">
  <collision><origin xyz="0 0 {h}" rpy="0 0 {roll}"/><geometry><box size="{a} {b} {length}"/></geometry></collision>
  <collision><origin xyz="0 0 {r}" rpy="0 0 0"/><geometry><cylinder radius="0.0001" length="{rod}"/></geometry></collision>
</link>
"#,
                h = length / 2.0,
                r = rod / 2.0,
            )
        })
        .collect();
    let urdf = format!(
        r#"<robot name="boxes"><link name="base"><collision><geometry><box size="0.05 0.12 0.02"/></geometry></collision></link>
<joint name="mount" type="fixed"><parent link="base"/><child link="camera"/><origin xyz="0 0 -0.03" rpy="0 0 0"/></joint>
<link name="camera"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
{fingers}</robot>"#
    );
    let dir = std::env::temp_dir().join(format!("hands-draft-boxes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("boxes.urdf");
    std::fs::write(&path, &urdf).unwrap();
    let model = hand_kinematics::HandModel::from_urdf_file(&path).unwrap();
    let draft = cli::draft_sidecar(&model, "boxes.urdf").unwrap();
    let sidecar = write_sidecar("draft-boxes", &draft, &path);
    let hand = hand_kinematics::Hand::load(sidecar.join("hand.toml")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_dir_all(&sidecar).ok();
    assert_eq!(hand.fingers.len(), rolls.len(), "{draft}");
    let radius = b / 2.0;
    for f in &hand.fingers {
        let hand_kinematics::Tip::Sphere { center, radius: r } = f.spec.tip else { panic!("{:?}", f.spec.tip) };
        assert!((r - radius).abs() < 1e-9, "{}: radius {r}", f.spec.tip_link);
        let expected = [0.0, 0.0, length + beyond - radius];
        assert!(center.iter().zip(expected).all(|(c, e)| (c - e).abs() < 1e-9), "{}: {center:?}", f.spec.tip_link);
    }
}
