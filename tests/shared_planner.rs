//! The planner with the real hands of `../shared/data/hands` (sidecars written here,
//! spherical fingertips, since the URDFs carry none) on the real objects of
//! `../shared/data/objects`. It either finds grasps, which pass the collision and
//! quality re-checks, or says why not. The chapter's uniform contact generator is used:
//! the hand-driven one needs pads facing the surface, and these sidecars have spheres. Skips, saying why, when the folder is absent.

use hand_kinematics::{Constraints, Sidecar, Tip};
use planner::{Error, Generator, PlanConfig, Setup, SetupOptions, TaskSpace};
use std::time::Duration;

/// (folder, URDF, fingertip links with the thumb first).
const HANDS: &[(&str, &str, &[&str])] = &[
    ("barrett_bh282_robotnik", "bh282.urdf", &["bh_finger_33_link", "bh_finger_13_link", "bh_finger_23_link"]),
    (
        "allegro_right_dexurdf",
        "allegro_hand_right.urdf",
        &["link_15.0_tip", "link_3.0_tip", "link_7.0_tip", "link_11.0_tip"],
    ),
    ("schunk_sdh_ipa320", "schunk_sdh.urdf", &["sdh_thumb_3_link", "sdh_finger_13_link", "sdh_finger_23_link"]),
    ("robotiq_2f85_rosindustrial", "robotiq_arg2f_85_model.urdf", &["left_inner_finger_pad", "right_inner_finger_pad"]),
];

const OBJECTS: &[&str] = &["ycb_006_mustard_bottle.obj", "ycb_003_cracker_box.obj"];

fn sidecar(dir: &std::path::Path, folder: &str, urdf: &str, tips: &[&str]) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("grasp-shared-{}-{folder}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let sidecar = Sidecar {
        name: folder.into(),
        urdf: dir.join(folder).join(urdf).display().to_string(),
        fingers: crate::fingers(tips, Tip::Sphere { center: [0.0; 3], radius: 0.008 }),
        constraints: Constraints { min_contact_distance: 0.01, max_contact_distance: 0.3 },
    };
    std::fs::write(out.join("hand.toml"), toml_text(&sidecar)).unwrap();
    out
}

fn toml_text(s: &Sidecar) -> String {
    let mut t = format!("name = {:?}\nurdf = {:?}\n", s.name, s.urdf);
    for f in &s.fingers {
        let Tip::Sphere { radius, .. } = f.tip else { unreachable!() };
        t += &format!(
            "[[fingers]]\nname = {:?}\ntip_link = {:?}\nthumb = {}\nmax_force = {}\ntip = {{ kind = \"sphere\", center = [0, 0, 0], radius = {radius} }}\n",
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
    for &(folder, urdf, tips) in HANDS {
        // Without a sidecar the planner refuses the hand by name.
        match Setup::load(
            &data.join("hands").join(folder),
            &data.join("objects").join(OBJECTS[0]),
            SetupOptions::default(),
        ) {
            Err(Error::NoSidecar { .. }) => {}
            other => panic!("{folder} without a sidecar: {:?}", other.err()),
        }
        let hand = sidecar(&data.join("hands"), folder, urdf, tips);
        for object in OBJECTS {
            let path = data.join("objects").join(object);
            let options = || SetupOptions { generator: Generator::Uniform, ..SetupOptions::default() };
            let setup = match Setup::load(&hand, &path, options()) {
                Ok(s) => s,
                Err(e @ Error::NotClosed { .. }) => {
                    println!("{folder} / {object}: {e}; planning with the sphere TWS");
                    Setup::load(&hand, &path, SetupOptions { tws: TaskSpace::Sphere, ..options() })
                        .unwrap_or_else(|e| panic!("{folder} / {object}: {e}"))
                }
                Err(e) => panic!("{folder} / {object}: {e}"),
            };
            let config = PlanConfig { grasps: 1, time_limit: Duration::from_secs(3), ..PlanConfig::default() };
            let plan = setup.planner().unwrap().plan(&config).unwrap();
            match plan.diagnosis() {
                Some(why) => {
                    println!("{folder} / {object}: {why}");
                    assert!(why.contains("stage") && why.contains("candidates"), "{why}");
                }
                None => {
                    let g = &plan.grasps[0];
                    println!(
                        "{folder} / {object}: Q in [{:.4}, {:.4}] after {:?}",
                        g.quality.lower, g.quality.upper, plan.time_to_first
                    );
                    let checker = setup.checker.as_ref().unwrap();
                    for link in checker.report(&g.grasp, &g.configuration).unwrap() {
                        assert!(link.collision.is_none(), "{folder} / {object}: {:?}", link.collision);
                    }
                    assert!(setup.measure(&g.grasp).is_force_closure());
                }
            }
        }
        std::fs::remove_dir_all(&hand).ok();
    }
}
