//! The planner with the real hands of `../shared/data/hands` (sidecars written here,
//! spherical fingertips placed at the ends of the distal links' meshes, since the URDFs
//! carry no fingertip frames) on the real objects of `../shared/data/objects`, with the
//! default, hand-driven contact generator. The three- and four-fingered hands find a
//! grasp on every object within a fixed candidate budget, which passes the collision and quality
//! re-checks; the parallel jaw cannot with point contacts (they lie on a line) and says so,
//! and the Robotiq and Franka jaws can with soft pads.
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
/// Candidates for a parallel jaw on an object wider than its opening every way.
const BUDGET_OVERSIZE: u64 = 3000;

/// Plan to the first grasp within `budget` candidates: a budget, not a time limit, so
/// that the outcome does not depend on the machine (the time limit is only a guard).
fn first_grasp_within(budget: u64) -> PlanConfig {
    PlanConfig { grasps: 1, time_limit: Duration::from_secs(300), max_candidates: budget, ..PlanConfig::default() }
}

fn sidecar(dir: &std::path::Path, hand: &RealHand) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("grasp-shared-{}-{}", std::process::id(), hand.folder));
    std::fs::create_dir_all(&out).unwrap();
    let sidecar = Sidecar {
        name: hand.folder.into(),
        urdf: dir.join(hand.folder).join(hand.urdf).display().to_string(),
        fingers: crate::fingers(hand.tips, Tip::Sphere { center: hand.centre, radius: hand.radius }),
        constraints: Constraints { min_contact_distance: 0.01, max_contact_distance: 0.3 },
        torsion: 0.0,
    };
    std::fs::write(out.join("hand.toml"), toml::to_string(&sidecar).unwrap()).unwrap();
    out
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
            let config = first_grasp_within(if hand.grasps { BUDGET } else { BUDGET_WITHOUT_GRASPS });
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
/// thumb (for the jaws, the two pad links as the only fingers: the Robotiq's inner
/// knuckles are linkage bars, and the pads soft), tips that `hand info` does not flag, and
/// grasps on real objects standing on a table (`Table::Base`) within the candidate budget,
/// every link above it.
#[test]
fn drafted_sidecars_plan_on_real_objects() {
    let Some(data) = tests::shared_data("") else { return };
    let multi = HANDS.iter().filter(|h| h.grasps).map(|h| (h.folder, h.urdf, h.tips.to_vec(), false));
    let jaws = JAWS.iter().map(|j| (j.folder, j.urdf, j.pads.iter().map(|p| p.0).collect::<Vec<_>>(), true));
    for (folder, urdf_name, tips, jaw) in multi.chain(jaws) {
        let urdf = data.join("hands").join(folder).join(urdf_name);
        let model = hand_kinematics::HandModel::from_urdf_file(&urdf).unwrap();
        let draft = cli::draft_sidecar(&model, urdf_name).unwrap();
        let dir = std::env::temp_dir().join(format!("grasp-draft-{}-{}", std::process::id(), folder));
        std::fs::create_dir_all(&dir).unwrap();
        let text = draft.replace(&format!("urdf = {urdf_name:?}"), &format!("urdf = {:?}", urdf.display().to_string()));
        std::fs::write(dir.join("hand.toml"), text).unwrap();
        let loaded = cli::LoadedHand::load(dir.to_str().unwrap()).unwrap();
        let sidecar = loaded.hand.as_ref().unwrap();
        let links: Vec<&str> = sidecar.fingers.iter().map(|f| f.spec.tip_link.as_str()).collect();
        if jaw {
            let mut sorted = links.clone();
            sorted.sort();
            assert_eq!(sorted, tips, "{folder}");
            assert_eq!(sidecar.torsion, cli::DRAFT_TORSION, "{folder}");
            // The pads face each other.
            let poses = sidecar.model.forward(&vec![0.0; sidecar.model.n_dofs()]).unwrap();
            let facing: Vec<nalgebra::Vector3<f64>> =
                sidecar.fingers.iter().map(|f| poses[f.link].rotation * f.direction().expect("a pad")).collect();
            assert!(facing[0].dot(&facing[1]) < -0.99, "{folder}: {facing:?}");
        } else {
            let thumb: Vec<&str> =
                sidecar.fingers.iter().filter(|f| f.spec.thumb).map(|f| f.spec.tip_link.as_str()).collect();
            assert_eq!(thumb, [tips[0]], "{folder}");
            assert_eq!(sidecar.torsion, 0.0, "{folder}");
        }
        let info = cli::HandInfo::new(&loaded);
        assert!(info.warnings.is_empty(), "{folder}: {:?}", info.warnings);
        for object in ["ycb_006_mustard_bottle.obj", "ycb_011_banana.obj"] {
            let options = SetupOptions { table: planner::Table::Base, ..SetupOptions::default() };
            let setup = Setup::load(&dir, &data.join("objects").join(object), options).unwrap();
            let config = first_grasp_within(BUDGET);
            let plan = setup.planner().unwrap().plan(&config).unwrap();
            assert!(plan.diagnosis().is_none(), "{folder} / {object}: {:?}", plan.diagnosis());
            let g = &plan.grasps[0];
            println!("drafted {folder} / {object} on a table: first grasp at candidate {}", g.candidate);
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
                    assert!(lowest >= table - 5e-4 - 1e-9, "{folder} / {object}: {} at {lowest} m", link.name);
                }
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// A real parallel-jaw gripper as the soft-pad suite uses it: each jaw's pad (the
/// contact point on its inner face, the face's outward normal and a radius, in the pad
/// link's frame) and the largest opening.
struct RealJaw {
    folder: &'static str,
    urdf: &'static str,
    /// `(link, point, normal)` per jaw.
    pads: [(&'static str, [f64; 3], [f64; 3]); 2],
    radius: f64,
    opening: f64,
}

/// The Robotiq 2F-85's pads are 22 × 6.35 × 37.5 mm boxes facing −y in their frames
/// (85 mm apart when open); the Franka hand's fingers have their inner faces at y = 0 of
/// the finger frames, 9 mm from the fingertip, the right finger's mesh turned by π.
const JAWS: &[RealJaw] = &[
    RealJaw {
        folder: "robotiq_2f85_rosindustrial",
        urdf: "robotiq_arg2f_85_model.urdf",
        pads: [
            ("left_inner_finger_pad", [0.0, -0.003175, 0.0], [0.0, -1.0, 0.0]),
            ("right_inner_finger_pad", [0.0, -0.003175, 0.0], [0.0, -1.0, 0.0]),
        ],
        radius: 0.011,
        opening: 0.085,
    },
    RealJaw {
        folder: "franka_panda_hand_pybullet",
        urdf: "panda_hand.urdf",
        pads: [
            ("panda_leftfinger", [0.0, 0.0, 0.045], [0.0, -1.0, 0.0]),
            ("panda_rightfinger", [0.0, 0.0, 0.045], [0.0, 1.0, 0.0]),
        ],
        radius: 0.008,
        opening: 0.08,
    },
];

/// Real parallel-jaw grippers with soft pads (γ = 2 mm) grasp every real object they
/// can open around within the candidate budget: reachable, clear of the object by the
/// full report, force closure with soft fingers and (recomputed with the same contacts)
/// not with point contacts.
#[test]
fn real_parallel_jaws_grasp_with_soft_pads() {
    let Some(data) = tests::shared_data("") else { return };
    for jaw in JAWS {
        let dir = std::env::temp_dir().join(format!("grasp-jaw-{}-{}", std::process::id(), jaw.folder));
        std::fs::create_dir_all(&dir).unwrap();
        let fingers = jaw
            .pads
            .iter()
            .enumerate()
            .map(|(i, &(link, point, normal))| hand_kinematics::FingerSpec {
                name: link.into(),
                tip_link: link.into(),
                tip: Tip::Pad { point, normal, radius: jaw.radius },
                thumb: i == 0,
                max_force: 50.0,
            })
            .collect();
        let sidecar = Sidecar {
            name: jaw.folder.into(),
            urdf: data.join("hands").join(jaw.folder).join(jaw.urdf).display().to_string(),
            fingers,
            constraints: Constraints { min_contact_distance: 0.0, max_contact_distance: jaw.opening },
            torsion: 0.002,
        };
        std::fs::write(dir.join("hand.toml"), toml::to_string(&sidecar).unwrap()).unwrap();
        for object in OBJECTS {
            let path = data.join("objects").join(object);
            let setup = match Setup::load(&dir, &path, SetupOptions::default()) {
                Ok(s) => s,
                Err(Error::NotClosed { .. }) => {
                    Setup::load(&dir, &path, SetupOptions { tws: TaskSpace::Sphere, ..SetupOptions::default() })
                        .unwrap_or_else(|e| panic!("{} / {object}: {e}", jaw.folder))
                }
                Err(e) => panic!("{} / {object}: {e}", jaw.folder),
            };
            assert_eq!(setup.friction.torsion(), 0.002);
            // An object wider than the opening every way (the Franka's 80 mm against the
            // mugs' 82 mm bodies) can only be taken by a rim, a wall or the handle, which
            // the jaws' pads meet far more rarely: the first grasp of the Franka on the
            // collision mug (six solid bodies, no rim) came at candidate 1,176.
            let (lo, hi) = setup.mesh.bounding_box();
            let narrowest = (hi - lo).min();
            let budget = if narrowest > jaw.opening { BUDGET_OVERSIZE } else { BUDGET };
            let config = first_grasp_within(budget);
            let plan = setup.planner().unwrap().plan(&config).unwrap();
            assert!(plan.diagnosis().is_none(), "{} / {object}: {:?}", jaw.folder, plan.diagnosis());
            let g = &plan.grasps[0];
            println!(
                "{} / {object}: soft pads, Q in [{:.4}, {:.4}] at candidate {} (narrowest side {:.0} mm)",
                jaw.folder,
                g.quality.lower,
                g.quality.upper,
                g.candidate,
                narrowest * 1e3
            );
            let checker = setup.checker.as_ref().unwrap();
            for link in checker.report(&g.grasp, &g.configuration).unwrap() {
                assert!(link.collision.is_none(), "{} / {object}: {:?}", jaw.folder, link.collision);
            }
            assert!(setup.measure(&g.grasp).is_force_closure());
            let point = grasp::Friction::new(setup.friction.mu()).unwrap();
            let q = wrench::SphereEvaluator::new(point, setup.reference, wrench::Method::Exact)
                .unwrap()
                .try_quality(&g.grasp)
                .unwrap();
            assert!(matches!(q.quality, grasp::Quality::NotForceClosure(_)), "{} / {object}: {q:?}", jaw.folder);
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
