//! The collision checker with the real hands of `../shared/data/hands` (meshes in STL,
//! OBJ and COLLADA, and primitives) against the real objects of `../shared/data/objects`,
//! open meshes included. Skips, saying why, when the folder is absent.
//!
//! For each hand and object: the hand 1 m away is clear; its largest shape straddling
//! the surface collides, on that link; and on a closed object, its smallest shape placed
//! deeper inside than its own size is reported inside.

use collision::Checker;
use grasp::{Contact, Grasp, HandConfiguration};
use hand_kinematics::{Constraints, FingerSpec, Hand, HandModel, Sidecar, Tip};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// (folder, URDF, a fingertip link).
const HANDS: &[(&str, &str, &str)] = &[
    ("barrett_bh282_robotnik", "bh282.urdf", "bh_finger_13_link"),
    ("allegro_right_dexurdf", "allegro_hand_right.urdf", "link_3.0_tip"),
    ("robotiq_2f85_rosindustrial", "robotiq_arg2f_85_model.urdf", "left_inner_finger_pad"),
    ("franka_panda_hand_pybullet", "panda_hand.urdf", "panda_leftfinger"),
    ("schunk_sdh_ipa320", "schunk_sdh.urdf", "sdh_finger_13_link"),
];

fn hand(dir: &std::path::Path, folder: &str, file: &str, tip: &str) -> Hand {
    let model = HandModel::from_urdf_file(dir.join(folder).join(file)).unwrap();
    let sidecar = Sidecar {
        name: folder.into(),
        urdf: file.into(),
        fingers: vec![FingerSpec {
            name: tip.into(),
            tip_link: tip.into(),
            tip: Tip::Pad { point: [0.0; 3], normal: [1.0, 0.0, 0.0], radius: 0.01 },
            thumb: false,
            max_force: 10.0,
        }],
        constraints: Constraints { min_contact_distance: 0.0, max_contact_distance: 1.0 },
        torsion: 0.0,
    };
    Hand::new(model, sidecar, dir.join(folder)).unwrap()
}

fn placed(q: &[f64], translation: Vector3<f64>) -> HandConfiguration {
    HandConfiguration {
        object_from_palm: Isometry3::from_parts(Translation3::from(translation), UnitQuaternion::identity()),
        joints: q.to_vec(),
        assignment: vec![],
        position_residual: 0.0,
        normal_residual: 0.0,
    }
}

#[test]
fn real_hands_against_real_objects() {
    let data = tests::workspace_root().join("../shared/data");
    if !data.is_dir() {
        println!("skipped: {} is absent", data.display());
        return;
    }
    let objects = tests::obj_files(&data.join("objects"));
    let far = Grasp::new(vec![Contact::new([9.0, 9.0, 9.0], [0.0, 0.0, 1.0]).unwrap()]).unwrap();
    for &(folder, file, tip) in HANDS {
        let hand = hand(&data.join("hands"), folder, file, tip);
        let q: Vec<f64> = hand
            .model
            .limits()
            .iter()
            .map(|&(lo, hi)| if lo.is_finite() && hi.is_finite() { 0.5 * (lo + hi) } else { 0.0 })
            .collect();
        let poses = hand.model.forward(&q).unwrap();
        for path in &objects {
            let mesh = object::Mesh::load(path, Default::default()).unwrap();
            let name = path.file_name().unwrap().to_string_lossy();
            let checker = Checker::from_mesh(hand.clone(), &mesh).unwrap_or_else(|e| panic!("{folder} / {name}: {e}"));
            let shapes = checker.shapes();
            assert!(!shapes.is_empty(), "{folder} has collision geometry");
            let centre = |s: &(usize, nalgebra::Point3<f64>, f64)| poses[s.0] * s.1;
            // 1 m away: clear.
            let away = placed(&q, Vector3::new(1.0, 1.0, 1.0));
            assert!(checker.report(&far, &away).unwrap().iter().all(|r| r.collision.is_none()), "{folder} / {name}");
            // The largest shape's centre on a surface point: that link collides.
            let big = shapes.iter().max_by(|a, b| a.2.total_cmp(&b.2)).unwrap();
            let surface = mesh.vertices()[mesh.triangles()[0][0] as usize];
            let config = placed(&q, surface - centre(big));
            let report = checker.report(&far, &config).unwrap();
            let link = &hand.model.links()[big.0].name;
            let hit = report.iter().find(|r| &r.link == link).unwrap();
            assert!(hit.collision.is_some(), "{folder} / {name}: {link} straddles the surface: {hit:?}");
            // Closed objects: the smallest shape deep inside is "inside".
            let small = shapes.iter().min_by(|a, b| a.2.total_cmp(&b.2)).unwrap();
            let inside_point = checker.object().is_closed().then(|| {
                // The deepest of the mesh's vertices pushed inward along the area-weighted normals.
                let (lo, hi) = mesh.bounding_box();
                let mut best = (f64::INFINITY, nalgebra::Point3::origin());
                for i in 0..=8 {
                    for j in 0..=8 {
                        for k in 0..=8 {
                            let t = Vector3::new(i as f64, j as f64, k as f64) / 8.0;
                            let p = lo + (hi - lo).component_mul(&t);
                            let d = checker.object().signed_distance(&p);
                            if d < best.0 {
                                best = (d, p);
                            }
                        }
                    }
                }
                best
            });
            let mut inside = "open mesh: not tested";
            if let Some((depth, p)) = inside_point
                && depth < -small.2
            {
                let config = placed(&q, p - centre(small));
                let report = checker.report(&far, &config).unwrap();
                let link = &hand.model.links()[small.0].name;
                let r = report.iter().find(|r| &r.link == link).unwrap();
                let c = r.collision.as_ref().unwrap_or_else(|| panic!("{folder} / {name}: {link} inside: {r:?}"));
                assert_eq!(c.kind, grasp::CollisionKind::Inside, "{folder} / {name}");
                inside = "inside detected";
            } else if inside_point.is_some() {
                inside = "closed, but thinner than the smallest link";
            }
            println!(
                "{folder} / {name}: {} shapes; straddling {link}: {:.1} mm; {inside}",
                shapes.len(),
                hit.depth * 1e3
            );
        }
    }
}
