//! `grasp quality`: the file format, its errors, and the bundled example.

use cli::{Error, QualityInput, QualityOptions, Tws, evaluate};
use wrench::{EdgeConvention, Method};

fn example() -> QualityInput {
    let path = tests::workspace_root().join("objects/sphere_r50mm.grasps.json");
    QualityInput::read(path.to_str().unwrap()).unwrap()
}

#[test]
fn bundled_example_verdicts() {
    let lines = evaluate(&example(), &QualityOptions::default()).unwrap();
    let verdicts: Vec<&str> = lines.iter().map(|l| l.verdict.as_str()).collect();
    assert_eq!(
        verdicts,
        [
            "force_closure",
            "force_closure",
            "not_force_closure",
            "force_closure",
            "not_force_closure",
            "force_closure",
            "force_closure"
        ]
    );
    for l in &lines {
        assert!(l.lower <= l.upper);
        if l.force_closure {
            assert!(l.upper - l.lower <= 1e-3 * l.upper + 1e-9, "{l:?}");
        }
    }
    // More friction never hurts: grasp 6 is grasp 0 with μ = 1.
    assert!(lines[6].lower > lines[0].upper);
    // Three equator contacts: the weakest direction is along the axis. Each finger can
    // push up with at most sin(atan μ) = 1/√5 N, so Q ≤ 3/√5 N.
    assert!(lines[1].upper <= 3.0 / 5f64.sqrt() + 1e-9, "{:?}", lines[1]);
}

/// A not-force-closure line carries its proof: a unit direction along which the grasp's
/// own wrench space (the file's μ, reference and λ) reaches no further than `upper`;
/// other lines carry none, and the JSON writes the field only where there is one.
#[test]
fn a_not_force_closure_line_carries_its_witness() {
    use wrench::Support;
    let input = example();
    let lines = evaluate(&input, &QualityOptions::default()).unwrap();
    for l in &lines {
        let json = serde_json::to_value(l).unwrap();
        match l.verdict {
            cli::Verdict::NotForceClosure => {
                let u = grasp::Wrench::from(l.witness.expect("a witness"));
                assert!((u.norm() - 1.0).abs() < 1e-9, "{l:?}");
                let p = cli::prepare(&input, l.index).unwrap();
                let gws = wrench::GraspWrenchSpace::new(&p.grasp, p.friction, &p.reference);
                let (h, _) = gws.support(&u);
                assert!(h <= l.upper && l.upper <= 1e-12, "{l:?}: support {h:e} along the witness");
                assert_eq!(json["witness"].as_array().map(|a| a.len()), Some(6), "{json}");
            }
            _ => {
                assert!(l.witness.is_none() && json.get("witness").is_none(), "{json}");
            }
        }
    }
    assert_eq!(lines.iter().filter(|l| l.witness.is_some()).count(), 2);
}

#[test]
fn output_line_has_the_documented_fields() {
    let lines = evaluate(&example(), &QualityOptions::default()).unwrap();
    let json: serde_json::Value = serde_json::to_value(&lines[0]).unwrap();
    for key in ["index", "force_closure", "verdict", "lower", "upper", "converged", "iterations", "micros"] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
}

/// `converged` says whether the bounds met the tolerance: every decided line of the
/// bundled example does at the defaults; with a budget of one step, the force-closure
/// lines say so exactly when their bounds are within the tolerance, and some are not.
#[test]
fn converged_says_whether_the_tolerance_was_met() {
    let lines = evaluate(&example(), &QualityOptions::default()).unwrap();
    assert!(lines.iter().all(|l| l.converged == (l.verdict != cli::Verdict::Undecided)), "{lines:?}");
    let config = wrench::QualityConfig { max_iterations: 1, ..wrench::QualityConfig::default() };
    let short = evaluate(&example(), &QualityOptions { config, ..QualityOptions::default() }).unwrap();
    let mut open = 0;
    for l in short.iter().filter(|l| l.force_closure) {
        let within = l.upper - l.lower <= (config.rel_tol * l.upper).max(config.abs_tol);
        assert_eq!(l.converged, within, "{l:?}");
        open += !within as usize;
    }
    assert!(open > 0, "{short:?}");
}

#[test]
fn baselines_are_ordered() {
    let input = example();
    let run = |method| evaluate(&input, &QualityOptions { method, ..QualityOptions::default() }).unwrap();
    let exact = run(Method::Exact);
    let l1 = run(Method::L1 { edges: 8, convention: EdgeConvention::UnitNorm });
    let linf = run(Method::Linf { edges: 8, convention: EdgeConvention::UnitNorm });
    for i in 0..exact.len() {
        assert!(l1[i].lower <= linf[i].upper * (1.0 + 1e-9), "grasp {i}");
        assert!(linf[i].lower <= exact[i].upper * (1.0 + 1e-9), "grasp {i}");
    }
}

/// With the file's task wrenches, the verdicts are the sphere measure's: grasps 2 and 4
/// cannot resist one of them, and say which, with a witness along which the grasp's own
/// wrench space reaches no further than 10⁻¹² N (plus rounding) while that task wrench
/// (its torque over λ) has a positive component, so its scale is at most `upper`.
/// (Grasp 4, whose wrench space is six-dimensional with the origin on its boundary,
/// was once left `undecided` with bounds [0, 2.4·10⁻¹³].)
#[test]
fn task_wrenches() {
    use wrench::Support;
    let input = example();
    let lines = evaluate(&input, &QualityOptions { tws: Tws::Wrenches, ..QualityOptions::default() }).unwrap();
    let sphere = evaluate(&input, &QualityOptions::default()).unwrap();
    let verdicts = |ls: &[cli::QualityLine]| ls.iter().map(|l| l.verdict).collect::<Vec<_>>();
    assert_eq!(verdicts(&lines), verdicts(&sphere));
    let tasks = input.task_wrenches.as_ref().expect("the example has task wrenches");
    for l in &lines {
        let worst = l.worst_task.expect("a task line names its weakest task");
        assert!(l.converged && l.lower <= l.upper, "{l:?}");
        match l.verdict {
            cli::Verdict::NotForceClosure => {
                let u = grasp::Wrench::from(l.witness.expect("a witness"));
                let p = cli::prepare(&input, l.index).unwrap();
                let gws = wrench::GraspWrenchSpace::new(&p.grasp, p.friction, &p.reference);
                let (h, _) = gws.support(&u);
                let lambda = p.reference.length();
                let t = tasks[worst];
                let t = grasp::Wrench::new(t[0], t[1], t[2], t[3] / lambda, t[4] / lambda, t[5] / lambda);
                assert!((u.norm() - 1.0).abs() < 1e-9 && u.dot(&t) > 0.0, "{l:?}");
                assert!(h <= 1e-12 && l.upper <= (h + 1e-12) / u.dot(&t), "{l:?}: support {h:e}");
            }
            _ => assert!(l.witness.is_none(), "{l:?}"),
        }
    }
}

fn error_of(text: &str) -> String {
    let err: Error = match QualityInput::parse(text) {
        Err(e) => e,
        Ok(input) => evaluate(&input, &QualityOptions::default()).unwrap_err(),
    };
    err.to_string()
}

/// One row: a bad file and the words its error must contain.
fn check(text: &str, words: &[&str]) {
    let e = error_of(text);
    for w in words {
        assert!(e.contains(w), "{e:?} lacks {w:?}");
    }
}

#[test]
fn bad_files_name_the_grasp_and_field() {
    let ok = r#"{"point":[0,0,0.05],"normal":[0,0,1]}"#;
    check(
        &format!(
            r#"{{"mu":0.5,"grasps":[{{"contacts":[{ok}]}},{{"contacts":[{ok},{{"point":[0,0,0],"normal":[0,0,0]}}]}}]}}"#
        ),
        &["grasp 1", "contact 1", "length"],
    );
    check(&format!(r#"{{"mu":-0.5,"grasps":[{{"contacts":[{ok}]}}]}}"#), &["grasp 0", "mu", "-0.5"]);
    check(&format!(r#"{{"grasps":[{{"contacts":[{ok}]}}]}}"#), &["grasp 0", "mu"]);
    check(
        &format!(r#"{{"mu":0.5,"torque_length":0,"grasps":[{{"contacts":[{ok}]}}]}}"#),
        &["grasp 0", "torque length", "0 m"],
    );
    check(r#"{"mu":0.5,"grasps":[{"contacts":[]}]}"#, &["grasp 0", "contacts"]);
    check(r#"{"mu":0.5,"grasps":[]}"#, &["no grasps"]);
    check(r#"{"mu":0.5,"grasps":[{"contacts":[{"point":[0,0],"normal":[0,0,1]}]}]}"#, &["parse"]);
    check(r#"{"mu":0.5,"grasps":[{"contacts":[{"point":[0,0,1e999],"normal":[0,0,1]}]}]}"#, &["parse"]);
    check(
        &format!(r#"{{"mu":0.5,"torsion":-0.01,"grasps":[{{"contacts":[{ok}]}}]}}"#),
        &["grasp 0", "torsion", "-0.01"],
    );
    check(
        &format!(r#"{{"mu":0.5,"grasps":[{{"contacts":[{ok}]}},{{"torsion":1e300,"contacts":[{ok}]}}]}}"#),
        &["grasp 1", "contact 0", "torsional friction", "torque lengths"],
    );
    // A torque length nine orders of magnitude below the grasp: the ratio is named.
    check(
        &format!(r#"{{"mu":0.5,"torque_length":1e-9,"grasps":[{{"contacts":[{ok}]}},{{"contacts":[{ok}]}}]}}"#),
        &["grasp 0", "contact 0", "5.000e7 torque lengths", "choose λ"],
    );
}

#[test]
fn task_tws_errors() {
    let ok = r#"{"mu":0.5,"grasps":[{"contacts":[{"point":[0,0,0.05],"normal":[0,0,1]}]}]"#;
    let run = |text: String| {
        evaluate(
            &QualityInput::parse(&text).unwrap(),
            &QualityOptions { tws: Tws::Wrenches, ..QualityOptions::default() },
        )
        .unwrap_err()
        .to_string()
    };
    assert!(run(format!("{ok}}}")).contains("task_wrenches"));
    assert!(run(format!(r#"{ok},"task_wrenches":[[0,0,0,0,0,0]]}}"#)).contains("task wrench 0 is zero"));
    let far = r#"{"mu":0.5,"torque_length":1e-9,"grasps":[{"contacts":[{"point":[0,0,0.05],"normal":[0,0,1]}]}]"#;
    assert!(run(format!(r#"{far},"task_wrenches":[[0,0,1,0,0,0]]}}"#)).contains("torque lengths"));
}

/// Options that cannot give the number asked for are errors, not ignored: a relative
/// tolerance outside (0, 1), and a linearised method with a TWS that measures the exact
/// GWS.
#[test]
fn options_that_cannot_apply_are_errors() {
    for value in [0.0, 1.0, 2.0, f64::NAN, -1e-3] {
        let config = wrench::QualityConfig { rel_tol: value, ..wrench::QualityConfig::default() };
        let e = evaluate(&example(), &QualityOptions { config, ..QualityOptions::default() }).unwrap_err();
        assert!(matches!(e, Error::RelTol { .. }), "{value}: {e}");
        assert!(e.to_string().contains("(0, 1)"), "{e}");
    }
    for tws in [Tws::Ows, Tws::OwsGravity, Tws::OwsExact] {
        let method = Method::L1 { edges: 8, convention: EdgeConvention::UnitNorm };
        let e = evaluate(&example(), &QualityOptions { method, tws, ..QualityOptions::default() }).unwrap_err();
        assert!(matches!(e, Error::MethodNeedsSphere { method: "l1", .. }), "{tws:?}: {e}");
    }
}

/// The lines with their timings zeroed.
fn untimed(lines: Vec<cli::QualityLine>) -> Vec<cli::QualityLine> {
    lines.into_iter().map(|l| cli::QualityLine { micros: 0.0, ..l }).collect()
}

#[test]
fn threads_keep_the_files_order_and_its_first_error() {
    // The example's grasps repeated, so that workers interleave.
    let mut input = example();
    let grasps = input.grasps.clone();
    for _ in 0..5 {
        input.grasps.extend(grasps.iter().cloned());
    }
    let run = |threads| evaluate(&input, &QualityOptions { threads, ..QualityOptions::default() });
    let one = untimed(run(1).unwrap());
    assert_eq!(one.len(), input.grasps.len());
    assert!(one.iter().enumerate().all(|(i, l)| l.index == i));
    for threads in [0, 2, 3, 64] {
        assert_eq!(untimed(run(threads).unwrap()), one, "{threads} threads");
    }
    // Two bad grasps: the error names the first, whatever thread met it.
    let ok = r#"{"point":[0,0,0.05],"normal":[0,0,1]}"#;
    let bad = r#"{"point":[0,0,0],"normal":[0,0,0]}"#;
    let good = format!(r#"{{"contacts":[{ok}]}}"#);
    let mut list = vec![good.clone(); 40];
    list[17] = format!(r#"{{"contacts":[{ok},{bad}]}}"#);
    list[31] = format!(r#"{{"contacts":[{bad}]}}"#);
    let text = format!(r#"{{"mu":0.5,"grasps":[{}]}}"#, list.join(","));
    let input = QualityInput::parse(&text).unwrap();
    for threads in [1, 2, 5] {
        let options = QualityOptions { threads, ..QualityOptions::default() };
        let e = evaluate(&input, &options).unwrap_err().to_string();
        assert!(e.contains("grasp 17"), "{threads} threads: {e}");
        // Streamed, the lines before the bad grasp come out, in order, and then the error.
        let mut seen = Vec::new();
        let r = cli::evaluate_each(&input, &options, None, &mut |line| {
            seen.push(line.index);
            Ok(())
        });
        assert!(r.unwrap_err().to_string().contains("grasp 17"), "{threads} threads");
        assert_eq!(seen, (0..17).collect::<Vec<_>>(), "{threads} threads");
    }
}

/// Two antipodal fingers (a parallel-jaw pinch) cannot resist a torque about their line,
/// but they can hold an object against gravity: with that task wrench alone the line
/// says so, with Q bracketing the closed form `2μ/√(1+μ²)` (it was `undecided` with
/// bounds [0, ∞) while a GWS of rank 5 had no task measure in its span).
#[test]
fn a_pinch_lifts_its_closed_form_against_gravity() {
    let text = r#"{"mu":0.5,"torque_length":0.05,
        "grasps":[{"contacts":[{"point":[0.05,0,0],"normal":[1,0,0]},{"point":[-0.05,0,0],"normal":[-1,0,0]}]}],
        "task_wrenches":[[0,0,-1,0,0,0]]}"#;
    let input = QualityInput::parse(text).unwrap();
    let lines = evaluate(&input, &QualityOptions { tws: Tws::Wrenches, ..QualityOptions::default() }).unwrap();
    let exact = 1.0 / 1.25f64.sqrt();
    let l = &lines[0];
    assert!(l.force_closure && l.converged && l.lower <= exact && exact <= l.upper, "{l:?}");
    let sphere = evaluate(&input, &QualityOptions::default()).unwrap();
    assert_eq!(sphere[0].verdict, cli::Verdict::NotForceClosure);
}

/// Soft fingers from the file: a pinch between two opposed pads is not force closure
/// with point contacts, and is with the file's torsional friction or a grasp's own; the
/// value is the library's for the same friction.
#[test]
fn a_files_torsion_makes_the_fingers_soft() {
    let pinch = r#"{"contacts":[{"point":[0,0,0.03],"normal":[0,0,1]},{"point":[0,0,-0.03],"normal":[0,0,-1]}]}"#;
    let own = r#"{"torsion":0.004,"contacts":[{"point":[0,0,0.03],"normal":[0,0,1]},{"point":[0,0,-0.03],"normal":[0,0,-1]}]}"#;
    let text = |torsion: &str| format!(r#"{{"mu":0.5,"torque_length":0.05,{torsion}"grasps":[{pinch},{own}]}}"#);
    let point = evaluate(&QualityInput::parse(&text("")).unwrap(), &QualityOptions::default()).unwrap();
    assert!(!point[0].force_closure && point[1].force_closure, "{point:?}");
    let input = QualityInput::parse(&text(r#""torsion":0.002,"#)).unwrap();
    let soft = evaluate(&input, &QualityOptions::default()).unwrap();
    assert!(soft[0].force_closure && soft[1].force_closure, "{soft:?}");
    // More torsion, more quality; each at most the pure twist's support 2γ/λ.
    assert!(soft[0].upper < soft[1].lower, "{soft:?}");
    assert!(soft[0].upper <= 2.0 * 0.002 / 0.05 * (1.0 + 1e-9) && soft[1].upper <= 2.0 * 0.004 / 0.05 * (1.0 + 1e-9));
    let p = cli::prepare(&input, 1).unwrap();
    assert_eq!(p.friction, grasp::Friction::soft(0.5, 0.004).unwrap());
    let library = wrench::SphereEvaluator::new(p.friction, p.reference, Method::Exact).unwrap().try_quality(&p.grasp);
    assert_eq!(library.unwrap().quality.bounds().lower, soft[1].lower);
}

/// A task wrench's scale is physical: the GWS's torques and the tasks' torques (N·m) are
/// both divided by the torque length λ, so the measure is the same whatever λ. The
/// example's tasks have torques, so a task torque scaled any other way shows.
#[test]
fn task_quality_does_not_depend_on_the_torque_length() {
    // The example's tasks, and one about y, so that every torque axis has one.
    let mut tasks = example().task_wrenches.unwrap();
    tasks.push([0.0, 0.0, 0.0, 0.0, 0.03, 0.0]);
    assert!((3..6).all(|axis| tasks.iter().any(|t| t[axis] != 0.0)));
    // Each task alone, so that every one of them is measured, not only the weakest.
    for (k, task) in tasks.iter().enumerate() {
        let at = |lambda: f64| {
            let input = QualityInput { torque_length: Some(lambda), task_wrenches: Some(vec![*task]), ..example() };
            assert!(input.grasps.iter().all(|g| g.torque_length.is_none()));
            evaluate(&input, &QualityOptions { tws: Tws::Wrenches, ..QualityOptions::default() }).unwrap()
        };
        let one = at(1.0);
        for lambda in [0.05, 0.01] {
            for (a, b) in one.iter().zip(&at(lambda)) {
                assert_eq!(a.verdict, b.verdict, "task {k}, λ = {lambda}: {a:?} {b:?}");
                if a.force_closure {
                    let slack = 1e-9 * a.upper;
                    assert!(
                        a.lower <= b.upper + slack && b.lower <= a.upper + slack,
                        "task {k}, λ = {lambda}: {a:?} {b:?}"
                    );
                }
            }
        }
    }
}

/// Each line's `micros` is its grasp's own time: positive, and together no more than the
/// run's wall time on one thread; for the sphere, the task and the OWS measures.
#[test]
fn each_line_is_timed_within_the_run() {
    let input = example();
    let ctx = cli::ObjectContext::load(
        tests::workspace_root().join("objects/sphere.obj").to_str().unwrap(),
        &cli::ObjectOptions { samples: 600, ..cli::ObjectOptions::default() },
    )
    .unwrap();
    for tws in [Tws::Sphere, Tws::Wrenches, Tws::Ows] {
        let options = QualityOptions { tws, threads: 1, ..QualityOptions::default() };
        let start = std::time::Instant::now();
        let lines = cli::evaluate_with_object(&input, &options, Some(&ctx)).unwrap();
        let wall = start.elapsed().as_secs_f64() * 1e6;
        let sum: f64 = lines.iter().map(|l| l.micros).sum();
        // Every measure takes more than 0.1 µs: a time in s, or off by 10⁶, shows.
        assert!(lines.iter().all(|l| l.micros > 0.1), "{tws:?}: {lines:?}");
        assert!(sum <= wall, "{tws:?}: {sum} µs in {wall} µs");
    }
}

/// The method names of `--method`.
#[test]
fn method_names_parse() {
    let c = EdgeConvention::UnitNorm;
    assert_eq!(cli::method("exact", 8, c), Some(Method::Exact));
    assert_eq!(cli::method("l1", 8, c), Some(Method::L1 { edges: 8, convention: c }));
    assert_eq!(cli::method("linf", 6, c), Some(Method::Linf { edges: 6, convention: c }));
    for bad in ["l2", "Exact", ""] {
        assert_eq!(cli::method(bad, 8, c), None, "{bad:?}");
    }
}
