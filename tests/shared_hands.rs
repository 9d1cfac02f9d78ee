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
    let Some(dir) = tests::shared_data("hands") else { return };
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

/// The IK round trip on real hands, with sidecars written here: the fingertip is the
/// origin of each tip link with its pad facing +x of that link (a convention for the
/// test; the URDFs carry no pad geometry).
#[test]
fn ik_round_trip_on_real_hands() {
    use hand_kinematics::{Constraints, Hand, IkConfig, IkSolver, Sidecar, Tip};
    use nalgebra::{Isometry3, Vector3};
    use rand::{RngExt, SeedableRng};
    let Some(dir) = tests::shared_data("hands") else { return };
    for &(folder, file, _, _, tips) in
        HANDS.iter().filter(|h| ["barrett_bh282_robotnik", "schunk_sdh_ipa320", "allegro_right_dexurdf"].contains(&h.0))
    {
        let model = HandModel::from_urdf_file(dir.join(folder).join(file)).unwrap();
        let sidecar = Sidecar {
            name: folder.into(),
            urdf: file.into(),
            fingers: crate::fingers(tips, Tip::Pad { point: [0.0; 3], normal: [1.0, 0.0, 0.0], radius: 0.01 }),
            constraints: Constraints { min_contact_distance: 0.0, max_contact_distance: 1.0 },
            torsion: 0.0,
        };
        let hand = Hand::new(model, sidecar, dir.join(folder)).unwrap();
        let solver = IkSolver::new(hand.clone(), IkConfig::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let n = 100;
        let mut solved = 0;
        for _ in 0..n {
            let q: Vec<f64> = hand
                .model
                .limits()
                .iter()
                .map(|&(lo, hi)| {
                    if lo.is_finite() && hi.is_finite() {
                        rng.random_range(lo..=hi)
                    } else {
                        rng.random_range(-3.0..3.0)
                    }
                })
                .collect();
            let palm = Isometry3::new(
                Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
                Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
            );
            let contacts = hand.pad_contacts(&q, &palm).unwrap();
            let assignment: Vec<usize> = (0..hand.fingers.len()).collect();
            if let Ok(c) = solver.solve_assigned(&contacts, &assignment) {
                assert!(c.position_residual <= 1e-4);
                solved += 1;
            }
        }
        println!("{folder}: {solved} of {n} round trips solved");
        assert!(solved >= 95, "{folder}: {solved} of {n}");
    }
}
