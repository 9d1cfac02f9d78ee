//! `grasp plan`: a plan's grasps read back by `grasp quality` give the same bounds; the
//! command-line helpers refuse bad values.

use cli::plan::{human_file, parse_duration};
use planner::{PlanConfig, PlanFile, Setup, SetupOptions};
use std::time::Duration;

/// Both for point contacts (the DLR Hand II) and for soft fingers (the parallel jaw's
/// pads, whose γ the plan records as the file's `torsion`).
#[test]
fn a_plan_feeds_straight_back_into_grasp_quality() {
    let root = tests::workspace_root();
    let object = root.join("objects/bottle.obj");
    for (hand, torsion, first) in [("dlr_hand_ii", None, "thumb"), ("parallel_jaw", Some(0.002), "left")] {
        let setup = Setup::load(&root.join("hands").join(hand), &object, SetupOptions::default()).unwrap();
        let plan = setup
            .planner()
            .unwrap()
            .plan(&PlanConfig {
                grasps: 2,
                max_candidates: 3000,
                time_limit: Duration::from_secs(600),
                ..PlanConfig::default()
            })
            .unwrap();
        assert!(!plan.grasps.is_empty(), "{hand}: {:?}", plan.diagnosis());
        let text = serde_json::to_string_pretty(&PlanFile::new(&setup, &plan, 1)).unwrap();
        // `grasp quality --input plan.json --object objects/bottle.obj --tws ows`
        let input = cli::QualityInput::parse(&text).unwrap();
        assert_eq!(input.torsion, torsion, "{hand}");
        let ctx = cli::ObjectContext::load(object.to_str().unwrap(), &cli::ObjectOptions::default()).unwrap();
        let options = cli::QualityOptions { tws: cli::Tws::Ows, ..cli::QualityOptions::default() };
        let lines = cli::evaluate_with_object(&input, &options, Some(&ctx)).unwrap();
        assert_eq!(lines.len(), plan.grasps.len());
        for (line, g) in lines.iter().zip(&plan.grasps) {
            assert!(line.force_closure, "{hand}: {line:?}");
            assert!((line.lower - g.quality.lower).abs() <= 1e-9 * g.quality.lower, "{line:?} vs {:?}", g.quality);
            assert!((line.upper - g.quality.upper).abs() <= 1e-9 * g.quality.upper, "{line:?} vs {:?}", g.quality);
        }
        // The fingers are named.
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["grasps"][0]["contacts"][0]["finger"], first);
        assert_eq!(v["grasps"][0]["quality"]["tws"], "ows");
        assert_eq!(v["stages"][5]["name"], "ik");
    }
}

#[test]
fn durations_and_human_files() {
    assert_eq!(parse_duration("2s").unwrap(), Duration::from_secs(2));
    assert_eq!(parse_duration("500ms").unwrap(), Duration::from_millis(500));
    assert_eq!(parse_duration("1.5").unwrap(), Duration::from_millis(1500));
    assert_eq!(parse_duration("1m").unwrap(), Duration::from_secs(60));
    for bad in ["0s", "0", "-1s", "nan", "2h", "fast"] {
        let e = parse_duration(bad).unwrap_err();
        assert!(e.contains(bad), "{e}");
    }
    assert_eq!(human_file("objects/glass.obj".as_ref()), std::path::Path::new("objects/glass.human.json"));
}
