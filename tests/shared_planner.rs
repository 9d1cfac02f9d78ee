//! The planner with the real hands of `../shared/data/hands` (sidecars written here,
//! spherical fingertips placed at the ends of the distal links' meshes, since the URDFs
//! carry no fingertip frames) on the real objects of `../shared/data/objects`, with the
//! default, hand-driven contact generator. The three- and four-fingered hands find a
//! grasp on every object within a fixed candidate budget, which passes the collision and quality
//! re-checks; the parallel jaw cannot (two point contacts lie on a line) and says so.
//! Skips, saying why, when the folder is absent.

use hand_kinematics::{Constraints, Sidecar, Tip};
use planner::{Error, PlanConfig, Setup, SetupOptions, TaskSpace};
use std::time::Duration;

/// A real hand as the suite uses it.
struct RealHand {
    folder: &'static str,
    urdf: &'static str,
    /// Fingertip links, the thumb first.
    tips: &'static [&'static str],
    /// The fingertip sphere's centre in the tip link's frame (m) and its radius (m), read
    /// off the distal link's mesh: the Barrett's distal links bend 42° toward the palm and
    /// end about (−40, 32, 0) mm from their joint; the SDH's run 68.5 mm along z, 28 mm
    /// wide; the Allegro's tip frames are at the fingertip spheres' centres.
    centre: [f64; 3],
    radius: f64,
    /// Whether a precision grasp with point contacts exists for it.
    grasps: bool,
}

const HANDS: &[RealHand] = &[
    RealHand {
        folder: "barrett_bh282_robotnik",
        urdf: "bh282.urdf",
        tips: &["bh_finger_33_link", "bh_finger_13_link", "bh_finger_23_link"],
        centre: [-0.040, 0.032, 0.0],
        radius: 0.008,
        grasps: true,
    },
    RealHand {
        folder: "allegro_right_dexurdf",
        urdf: "allegro_hand_right.urdf",
        tips: &["link_15.0_tip", "link_3.0_tip", "link_7.0_tip", "link_11.0_tip"],
        centre: [0.0; 3],
        radius: 0.012,
        grasps: true,
    },
    RealHand {
        folder: "schunk_sdh_ipa320",
        urdf: "schunk_sdh.urdf",
        tips: &["sdh_thumb_3_link", "sdh_finger_13_link", "sdh_finger_23_link"],
        centre: [0.0, 0.0, 0.055],
        radius: 0.013,
        grasps: true,
    },
    RealHand {
        folder: "robotiq_2f85_rosindustrial",
        urdf: "robotiq_arg2f_85_model.urdf",
        tips: &["left_inner_finger_pad", "right_inner_finger_pad"],
        centre: [0.0; 3],
        radius: 0.008,
        grasps: false,
    },
];

/// Every object of `../shared/data/objects`: scans, an artist's glass, a convex
/// decomposition (six bodies) and two open CAD mugs (planned with the sphere TWS, since
/// the OWS needs a closed volume's centre of mass).
const OBJECTS: &[&str] = &[
    "ycb_006_mustard_bottle.obj",
    "ycb_003_cracker_box.obj",
    "ycb_011_banana.obj",
    "ycb_011_banana_vhacd.obj",
    "wine_glass.obj",
    "pybullet_mug.obj",
    "pybullet_mug_col.obj",
];

/// Candidates each hand may draw per object (the generator places a whole hand per
/// candidate, so this is a few seconds); a hand that cannot grasp shows why in fewer.
const BUDGET: u64 = 300;
const BUDGET_WITHOUT_GRASPS: u64 = 60;

fn sidecar(dir: &std::path::Path, hand: &RealHand) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("grasp-shared-{}-{}", std::process::id(), hand.folder));
    std::fs::create_dir_all(&out).unwrap();
    let sidecar = Sidecar {
        name: hand.folder.into(),
        urdf: dir.join(hand.folder).join(hand.urdf).display().to_string(),
        fingers: crate::fingers(hand.tips, Tip::Sphere { center: hand.centre, radius: hand.radius }),
        constraints: Constraints { min_contact_distance: 0.01, max_contact_distance: 0.3 },
    };
    std::fs::write(out.join("hand.toml"), toml_text(&sidecar)).unwrap();
    out
}

fn toml_text(s: &Sidecar) -> String {
    let mut t = format!("name = {:?}\nurdf = {:?}\n", s.name, s.urdf);
    for f in &s.fingers {
        let Tip::Sphere { center: [x, y, z], radius } = f.tip else { unreachable!() };
        t += &format!(
            "[[fingers]]\nname = {:?}\ntip_link = {:?}\nthumb = {}\nmax_force = {}\ntip = {{ kind = \"sphere\", center = [{x}, {y}, {z}], radius = {radius} }}\n",
            f.name, f.tip_link, f.thumb, f.max_force
        );
    }
    t += &format!(
        "[constraints]\nmin_contact_distance = {}\nmax_contact_distance = {}\n",
        s.constraints.min_contact_distance, s.constraints.max_contact_distance
    );
    t
}

#[test]
fn real_hands_plan_on_real_objects_or_say_why_not() {
    let Some(data) = tests::shared_data("") else { return };
    for hand in HANDS {
        let folder = hand.folder;
        // Without a sidecar the planner refuses the hand by name.
        match Setup::load(
            &data.join("hands").join(folder),
            &data.join("objects").join(OBJECTS[0]),
            SetupOptions::default(),
        ) {
            Err(Error::NoSidecar { .. }) => {}
            other => panic!("{folder} without a sidecar: {:?}", other.err()),
        }
        let dir = sidecar(&data.join("hands"), hand);
        // The tips sit at the ends of the fingers, by `hand info`'s reckoning too (the
        // parallel jaw's spheres stand in at its pads' centres, which `hand info` rightly
        // flags: two point contacts cannot grasp either way).
        let info = cli::HandInfo::new(&cli::LoadedHand::load(dir.to_str().unwrap()).unwrap());
        assert_eq!(info.warnings.is_empty(), hand.grasps, "{folder}: {:?}", info.warnings);
        for object in OBJECTS {
            let path = data.join("objects").join(object);
            let setup = match Setup::load(&dir, &path, SetupOptions::default()) {
                Ok(s) => s,
                Err(e @ Error::NotClosed { .. }) => {
                    println!("{folder} / {object}: {e}; planning with the sphere TWS");
                    Setup::load(&dir, &path, SetupOptions { tws: TaskSpace::Sphere, ..SetupOptions::default() })
                        .unwrap_or_else(|e| panic!("{folder} / {object}: {e}"))
                }
                Err(e) => panic!("{folder} / {object}: {e}"),
            };
            // A candidate budget, not a time limit, so that the outcome does not depend
            // on the machine; the time limit is only a guard.
            let config = PlanConfig {
                grasps: 1,
                time_limit: Duration::from_secs(300),
                max_candidates: if hand.grasps { BUDGET } else { BUDGET_WITHOUT_GRASPS },
                ..PlanConfig::default()
            };
            let plan = setup.planner().unwrap().plan(&config).unwrap();
            match (plan.diagnosis(), hand.grasps) {
                (Some(why), false) => {
                    println!("{folder} / {object}: {why}");
                    assert!(why.contains("stage") && why.contains("candidates"), "{why}");
                }
                (Some(why), true) => panic!("{folder} / {object}: {why}"),
                (None, expected) => {
                    assert!(expected, "{folder} / {object}: a grasp with two point contacts");
                    let g = &plan.grasps[0];
                    let contacts = &plan.stages[0];
                    println!(
                        "{folder} / {object}: Q in [{:.4}, {:.4}] at candidate {} after {:?} ({:.1} ms per candidate placed)",
                        g.quality.lower,
                        g.quality.upper,
                        g.candidate,
                        plan.time_to_first,
                        1e3 * contacts.seconds / contacts.tried.max(1) as f64
                    );
                    let checker = setup.checker.as_ref().unwrap();
                    for link in checker.report(&g.grasp, &g.configuration).unwrap() {
                        assert!(link.collision.is_none(), "{folder} / {object}: {:?}", link.collision);
                    }
                    assert!(setup.measure(&g.grasp).is_force_closure());
                }
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// The sidecars that `grasp hand sidecar` drafts from the real URDFs alone: the right
/// thumb, tips that `hand info` does not flag, and grasps on real objects standing on a
/// table (`Table::Base`) within the candidate budget, every link above it.
#[test]
fn drafted_sidecars_plan_on_real_objects() {
    let Some(data) = tests::shared_data("") else { return };
    for hand in HANDS.iter().filter(|h| h.grasps) {
        let urdf = data.join("hands").join(hand.folder).join(hand.urdf);
        let model = hand_kinematics::HandModel::from_urdf_file(&urdf).unwrap();
        let draft = cli::draft_sidecar(&model, hand.urdf).unwrap();
        let dir = std::env::temp_dir().join(format!("grasp-draft-{}-{}", std::process::id(), hand.folder));
        std::fs::create_dir_all(&dir).unwrap();
        let text =
            draft.replace(&format!("urdf = {:?}", hand.urdf), &format!("urdf = {:?}", urdf.display().to_string()));
        std::fs::write(dir.join("hand.toml"), text).unwrap();
        let loaded = cli::LoadedHand::load(dir.to_str().unwrap()).unwrap();
        let sidecar = loaded.hand.as_ref().unwrap();
        let thumb: Vec<&str> =
            sidecar.fingers.iter().filter(|f| f.spec.thumb).map(|f| f.spec.tip_link.as_str()).collect();
        assert_eq!(thumb, [hand.tips[0]], "{}", hand.folder);
        let info = cli::HandInfo::new(&loaded);
        assert!(info.warnings.is_empty(), "{}: {:?}", hand.folder, info.warnings);
        for object in ["ycb_006_mustard_bottle.obj", "ycb_011_banana.obj"] {
            let options = SetupOptions { table: planner::Table::Base, ..SetupOptions::default() };
            let setup = Setup::load(&dir, &data.join("objects").join(object), options).unwrap();
            let config = PlanConfig {
                grasps: 1,
                time_limit: Duration::from_secs(300),
                max_candidates: BUDGET,
                ..PlanConfig::default()
            };
            let plan = setup.planner().unwrap().plan(&config).unwrap();
            assert!(plan.diagnosis().is_none(), "{} / {object}: {:?}", hand.folder, plan.diagnosis());
            let g = &plan.grasps[0];
            println!("drafted {} / {object} on a table: first grasp at candidate {}", hand.folder, g.candidate);
            // Every link above the table: each posed collision shape's vertices or
            // primitive extremes (the links' geometry as `hand info` samples it).
            let table = setup.mesh.bounding_box().0.z;
            let poses = sidecar.model.forward(&g.configuration.joints).unwrap();
            for (l, link) in sidecar.model.links().iter().enumerate() {
                for shape in &link.collision {
                    let lowest = cli::shape_points(shape)
                        .unwrap()
                        .iter()
                        .map(|p| (g.configuration.object_from_palm * poses[l] * p).z)
                        .fold(f64::INFINITY, f64::min);
                    assert!(lowest >= table - 5e-4 - 1e-9, "{} / {object}: {} at {lowest} m", hand.folder, link.name);
                }
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
