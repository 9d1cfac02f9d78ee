//! The real hands in `../shared/data/hands`: every URDF loads, and its movable, mimic
//! and independent joint counts match `../shared/data/MANIFEST.md`. Skips, saying why,
//! when the folder is absent.

use hand_kinematics::{Geometry, HandModel, JointKind};

/// (folder, URDF, movable joints, mimic joints, fingertip links named in MANIFEST.md)
const HANDS: &[(&str, &str, usize, usize, &[&str])] = &[
    ("barrett_bh282_robotnik", "bh282.urdf", 8, 4, &["bh_finger_13_link", "bh_finger_23_link", "bh_finger_33_link"]),
    (
        "allegro_right_dexurdf",
        "allegro_hand_right.urdf",
        16,
        0,
        &["link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"],
    ),
    (
        "robotiq_2f85_rosindustrial",
        "robotiq_arg2f_85_model.urdf",
        6,
        5,
        &["left_inner_finger_pad", "right_inner_finger_pad"],
    ),
    ("franka_panda_hand_pybullet", "panda_hand.urdf", 2, 1, &["panda_leftfinger", "panda_rightfinger"]),
    ("schunk_sdh_ipa320", "schunk_sdh.urdf", 8, 1, &["sdh_finger_13_link", "sdh_finger_23_link", "sdh_thumb_3_link"]),
];

#[test]
fn real_urdfs_load_with_the_manifest_joint_counts() {
    let dir = tests::workspace_root().join("../shared/data/hands");
    if !dir.is_dir() {
        println!("skipped: {} is absent", dir.display());
        return;
    }
    for &(folder, file, movable, mimic, tips) in HANDS {
        let path = dir.join(folder).join(file);
        let m = HandModel::from_urdf_file(&path).unwrap_or_else(|e| panic!("{folder}: {e}"));
        let n_movable = m.joints().iter().filter(|j| j.kind != JointKind::Fixed).count();
        let n_mimic = m.joints().iter().filter(|j| j.mimic.is_some()).count();
        assert_eq!((n_movable, n_mimic), (movable, mimic), "{folder}");
        assert_eq!(m.n_dofs(), movable - mimic, "{folder}");
        for t in tips {
            m.link_index(t).unwrap_or_else(|e| panic!("{folder}: {e}"));
        }
        // Every mesh path resolves to a file that exists.
        for l in m.links() {
            for s in l.collision.iter().chain(&l.visual) {
                if let Geometry::Mesh { path, .. } = &s.geometry {
                    assert!(path.exists(), "{folder}: {} is missing", path.display());
                }
            }
        }
        // Forward kinematics at the middle of every range gives finite poses.
        let q: Vec<f64> = m
            .limits()
            .iter()
            .map(|&(lo, hi)| if lo.is_finite() && hi.is_finite() { 0.5 * (lo + hi) } else { 0.0 })
            .collect();
        let poses = m.forward(&q).unwrap();
        assert!(poses.iter().all(|p| p.translation.vector.iter().all(|x| x.is_finite())), "{folder}");
        println!("{folder}: {} links, {} DOF", m.links().len(), m.n_dofs());
    }
}
