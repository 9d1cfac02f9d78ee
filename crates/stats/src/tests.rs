use super::*;
use std::path::PathBuf;

fn objects_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../objects")
}

fn small() -> StudyConfig {
    // A CI-sized run: two objects, 3 chunks (the last one short) per cell.
    StudyConfig {
        objects: vec!["cube".into(), "cone2".into()],
        contacts: vec![3, 4],
        samples: 2300,
        ows_samples: 1000,
        ..StudyConfig::quick()
    }
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stats-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn options(out: &Path, threads: usize) -> RunOptions {
    RunOptions { objects_dir: objects_dir(), out: out.to_path_buf(), threads, resume: false, progress: false }
}

fn counts(cells: &[Cell]) -> Vec<(String, CellKind, Counts)> {
    let out: Vec<_> = cells.iter().map(|c| (c.object.clone(), c.kind, c.counts.without_timings())).collect();
    // A comparison of these must compare something: every cell drew grasps and kept its
    // chunks, and only the timing is dropped.
    for ((_, _, k), c) in out.iter().zip(cells) {
        assert!(k.drawn > 0 && k.chunks == c.counts.chunks && k.cpu_seconds == 0.0, "{k:?}");
    }
    out
}

#[test]
fn results_do_not_depend_on_the_thread_count_and_shards_merge_exactly() {
    let config = small();
    let one = tmp("one");
    let two = tmp("two");
    let a = run(&config, &options(&one, 1)).unwrap();
    let b = run(&config, &options(&two, 2)).unwrap();
    assert_eq!(counts(&a), counts(&b));
    // Every cell drew what it had to, and the quality cells histogrammed every grasp.
    for c in &a {
        match c.kind {
            CellKind::ForceClosure { .. } => assert_eq!(c.counts.drawn, 2300),
            CellKind::Quality => {
                assert_eq!(c.counts.force_closure, 2300);
                assert_eq!(c.counts.histogram.iter().sum::<u64>(), 2300);
                assert!(c.counts.drawn > 2300);
            }
        }
        assert_eq!(c.counts.chunks, vec![0, 1, 2]);
    }
    // Each cell is its own object's: the chunks counted on that object add up to it, and
    // a quality cell carries that object's human grasp.
    for name in &config.objects {
        let object = PreparedObject::load(&objects_dir(), name, &config).unwrap();
        for c in a.iter().filter(|c| &c.object == name) {
            let mut expected = Counts::default();
            for chunk in 0..3 {
                expected.add(&object.run_chunk(c.kind, chunk, &config));
            }
            assert_eq!(c.counts.without_timings(), expected.without_timings(), "{name} {:?}", c.kind);
            let quality = c.kind == CellKind::Quality;
            assert_eq!(c.human, quality.then(|| object.human_quality()), "{name} {:?}", c.kind);
            assert_eq!(c.human_type, quality.then(|| object.human.grasp_type.clone()), "{name} {:?}", c.kind);
        }
    }
    // Shards 0/2 and 1/2, merged, equal the unsharded run.
    let dirs: Vec<PathBuf> = (0..2).map(|i| tmp(&format!("shard{i}"))).collect();
    for (i, d) in dirs.iter().enumerate() {
        let sharded = StudyConfig { shard: (i as u64, 2), ..config.clone() };
        run(&sharded, &options(d, 1)).unwrap();
    }
    let merged_dir = tmp("merged");
    let merged = merge_dirs(&dirs, &merged_dir).unwrap();
    assert_eq!(counts(&merged), counts(&a));
    // A shard given twice, or one missing, is refused.
    assert!(merge_dirs(&[dirs[0].clone(), dirs[0].clone()], &tmp("dup")).unwrap_err().to_string().contains("twice"));
    assert!(merge_dirs(&dirs[..1], &tmp("gap")).unwrap_err().to_string().contains("chunks present"));
    // The files a run writes.
    for f in [
        "config.json",
        "summary.json",
        "summary.md",
        "fc_ratio.csv",
        "quality_histograms.csv",
        "quality_vs_human.csv",
        "fig6_14_force_closure.png",
        "fig6_14_force_closure.svg",
        "fig6_15_quality.png",
        "fig6_15_quality.svg",
    ] {
        let p = one.join(f);
        assert!(std::fs::metadata(&p).map(|m| m.len() > 100).unwrap_or(false), "{} missing or empty", p.display());
    }
    let csv = std::fs::read_to_string(one.join("fc_ratio.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4, "header and 2 objects × 2 k");
    let svg = std::fs::read_to_string(one.join("fig6_14_force_closure.svg")).unwrap();
    assert!(svg.contains("force-closure candidates (%)") && svg.contains("3 contacts"), "axis label and legend");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["config"]["seed"], 1);
    assert_eq!(summary["timings"].as_array().unwrap().len(), 6);
    for d in [one, two, merged_dir].iter().chain(&dirs) {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn resume_skips_finished_cells() {
    let config = StudyConfig {
        objects: vec!["cube".into()],
        contacts: vec![3],
        samples: 500,
        ows_samples: 500,
        ..StudyConfig::quick()
    };
    let dir = tmp("resume");
    let first = run(&config, &options(&dir, 1)).unwrap();
    // Mark the finished fc3 cell so that a recomputation would be visible.
    let path = cell_path(&dir, "cube", CellKind::ForceClosure { k: 3 });
    let mut cell: Cell = report::read_json(&path).unwrap();
    cell.wall_seconds = -1.0;
    report::write_json(&path, &cell).unwrap();
    let again = run(&config, &RunOptions { resume: true, ..options(&dir, 1) }).unwrap();
    assert_eq!(again[0].wall_seconds, -1.0, "the finished cell was read back, not recomputed");
    assert_eq!(counts(&again), counts(&first));
    // Without --resume it is recomputed.
    let fresh = run(&config, &options(&dir, 1)).unwrap();
    assert!(fresh[0].wall_seconds >= 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_options_are_typed_errors() {
    let dir = tmp("bad");
    for (config, what) in [
        (StudyConfig { mu: 0.0, ..small() }, "--mu"),
        (StudyConfig { mu: f64::NAN, ..small() }, "--mu"),
        (StudyConfig { samples: 0, ..small() }, "--samples"),
        (StudyConfig { shard: (2, 2), ..small() }, "--shard"),
        (StudyConfig { contacts: vec![1], ..small() }, "--contacts"),
        (StudyConfig { contacts: vec![3, 13], ..small() }, "13 contacts"),
        (StudyConfig { shard: (0, 0), ..small() }, "0/0"),
        (StudyConfig { mu: f64::INFINITY, ..small() }, "--mu"),
        (StudyConfig { objects: vec![], ..small() }, "--objects"),
        (StudyConfig { quality_rel_tol: 0.0, ..small() }, "--quality-rel-tol"),
        (StudyConfig { quality_rel_tol: 1.0, ..small() }, "got 1"),
        (StudyConfig { quality_rel_tol: -0.5, ..small() }, "--quality-rel-tol"),
        (StudyConfig { quality_rel_tol: f64::NAN, ..small() }, "--quality-rel-tol"),
    ] {
        let e = run(&config, &options(&dir, 1)).unwrap_err().to_string();
        assert!(e.contains(what), "{e}");
    }
    let e = run(&StudyConfig { objects: vec!["no_such_object".into()], ..small() }, &options(&dir, 1)).unwrap_err();
    assert!(e.to_string().contains("no_such_object"), "{e}");
    // With 100,000 threads a quick run had not finished after two minutes; more than
    // MAX_THREADS is refused.
    let e = run(&small(), &options(&dir, grasp::MAX_THREADS + 1)).unwrap_err().to_string();
    assert!(e.contains("--threads") && e.contains(&(grasp::MAX_THREADS + 1).to_string()), "{e}");
    // MAX_THREADS itself is accepted.
    let one = StudyConfig { objects: vec!["cube".into()], contacts: vec![3], samples: 10, ows_samples: 200, ..small() };
    let cells = run(&one, &options(&dir, grasp::MAX_THREADS)).unwrap();
    assert_eq!(cells.iter().map(|c| c.counts.drawn).min(), Some(10));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interval_and_candidate_count_formulas() {
    // Wilson interval: contains p, shrinks with n.
    let (lo, hi) = wilson(50, 100);
    assert!(lo < 0.5 && hi > 0.5 && (hi - lo - 0.192).abs() < 0.005, "{lo} {hi}");
    // Its closed form at 50 of 100 and z = 1.96: (p + z²/2n ± z·√(p(1 − p)/n + z²/4n²)) / (1 + z²/n).
    assert!((lo - 0.403_831).abs() < 1e-6 && (hi - 0.596_169).abs() < 1e-6, "{lo} {hi}");
    let (lo2, hi2) = wilson(5000, 10000);
    assert!(hi2 - lo2 < 0.1 * (hi - lo) + 0.01);
    assert_eq!(wilson(0, 0), (0.0, 1.0));
    // The chapter's rule: 1 − (1 − p)^n ≥ 0.999.
    assert_eq!(candidates_needed(0.02, 0.999), Some(342));
    assert_eq!(candidates_needed(0.0, 0.999), None);
    let n = candidates_needed(0.083, 0.999).unwrap();
    assert!(1.0 - (1.0 - 0.083f64).powi(n as i32) >= 0.999 && 1.0 - (1.0 - 0.083f64).powi(n as i32 - 1) < 0.999);
}

#[test]
fn human_grasps_are_current_and_force_closure() {
    for (name, _, _, specs) in human::bundled_specs() {
        let mesh = object::Mesh::load(objects_dir().join(format!("{name}.obj")), Default::default()).unwrap();
        let h = HumanGrasp::load(&objects_dir().join(format!("{name}.human.json"))).unwrap();
        assert_eq!(h.contacts().len(), specs.len(), "{name}");
        for (c, &(finger, azimuth, z, _)) in h.contacts().iter().zip(&specs) {
            let (p, n) = human::place(&mesh, azimuth, z).unwrap();
            assert_eq!(c.finger, finger);
            for i in 0..3 {
                assert!(
                    (c.point[i] - p[i]).abs() < 1e-8 && (c.normal[i] - n[i]).abs() < 1e-8,
                    "{name}: rerun cargo xtask human"
                );
            }
        }
        let g = h.grasp().unwrap();
        let sphere = wrench::SphereEvaluator::new(
            Friction::new(0.5).unwrap(),
            grasp::TorqueReference::new([0.0, 0.0, 0.05], 0.05).unwrap(),
            wrench::Method::Exact,
        )
        .unwrap();
        assert!(
            matches!(sphere.try_quality(&g).unwrap().quality, Quality::ForceClosure(_)),
            "{name}'s human grasp is force closure"
        );
    }
}

#[test]
fn near_degenerate_mug_grasps_are_decided() {
    // Two random 4-contact mug grasps from the full study whose hull insertions once met
    // a visible region that did not link up by sub-ridge hashing (and were left
    // undecided); the hull now falls back to walking the shared faces.
    let config = StudyConfig::full();
    let p = PreparedObject::load(&objects_dir(), "mug", &config).unwrap();
    let friction = grasp::Friction::new(0.5).unwrap();
    let value = wrench::QualityConfig {
        rel_tol: 1e-2,
        goal: wrench::Goal::Histogram { bin_width: 0.005, threshold: 0.0568 },
        ..Default::default()
    };
    let grasps: [[([f64; 3], [f64; 3]); 4]; 2] = [
        [
            (
                [-0.03954857678098842, 0.005975740479154337, 0.07905560636475234],
                [-0.9852776594961453, 0.17096179016902557, 0.0],
            ),
            (
                [-0.035502781127373303, -0.005902255456799473, 0.07872421920978756],
                [0.9852776756456374, 0.17096169709712833, 0.0],
            ),
            ([-0.02770157483847816, -0.024241366752732522, 0.0], [0.0, 0.0, -1.0]),
            (
                [0.035468901616547824, -0.0060975081142363935, 0.028777954798675714],
                [-0.9852776756456374, 0.17096169709712833, 0.0],
            ),
        ],
        [
            (
                [-0.038700375383392764, 0.010083720836974633, 0.022329627804032953],
                [-0.963776030158613, 0.26671288624981027, 0.0],
            ),
            (
                [0.034667143745954594, -0.009665056431048825, 0.0793654666133104],
                [-0.9637760738013963, 0.26671272854508776, 0.0],
            ),
            (
                [0.00840264968531516, 0.0349985157162206, 0.027396781662611544],
                [-0.219101358138461, -0.9757021035448689, -0.0],
            ),
            (
                [0.03794983568103417, -0.012603584405954923, 0.07951973054494807],
                [0.9495283030118229, -0.31368136983169376, 0.0],
            ),
        ],
    ];
    for (i, contacts) in grasps.iter().enumerate() {
        let g = Grasp::new(contacts.iter().map(|(p, n)| Contact::new(*p, *n).unwrap()).collect()).unwrap();
        let q = ows_ellipsoid::ows_quality(&g, friction, &p.ellipsoid, &value).unwrap().quality;
        assert!(!matches!(q, Quality::Undecided(_)), "grasp {i}: {q:?}");
    }
}

/// The summary's figures are the counts' ratios: the force-closure ratio leaves the
/// undecided grasps out of its denominator, P(better than human) the grasps whose side
/// of the human grasp is undecided; each interval is Wilson's on the same counts, the
/// human grasp's value is the midpoint of its bounds and the mean bound width the sum
/// over the grasps. Made-up counts with both kinds of undecided, which the studies of
/// the tests rarely produce.
#[test]
fn the_summary_rows_are_the_counts_ratios() {
    let fc = Cell {
        object: "cube".into(),
        kind: CellKind::ForceClosure { k: 3 },
        counts: Counts { drawn: 1000, force_closure: 300, undecided: 40, chunks: vec![0], ..Default::default() },
        human: None,
        human_type: None,
        wall_seconds: 1.0,
    };
    let mut histogram = vec![0; BINS];
    histogram[3] = 500;
    histogram[40] = 300;
    let quality = Cell {
        object: "cube".into(),
        kind: CellKind::Quality,
        counts: Counts {
            drawn: 5000,
            force_closure: 800,
            undecided: 7,
            histogram,
            better_than_human: 200,
            human_undecided: 50,
            width_sum_pico: 800 * 2_000_000_000,
            chunks: vec![0],
            cpu_seconds: 2.0,
        },
        human: Some([0.17, 0.18]),
        human_type: Some("a test grasp".into()),
        wall_seconds: 1.0,
    };
    let dir = tmp("summary-rows");
    std::fs::create_dir_all(&dir).unwrap();
    let fc4 = Cell {
        kind: CellKind::ForceClosure { k: 4 },
        counts: Counts { drawn: 1000, force_closure: 500, undecided: 0, chunks: vec![0], ..Default::default() },
        ..fc.clone()
    };
    let config = StudyConfig { objects: vec!["cube".into()], contacts: vec![3, 4], ..StudyConfig::quick() };
    write_outputs(&dir, &config, &[fc, fc4, quality]).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let close = |v: &serde_json::Value, want: f64| (v.as_f64().unwrap() - want).abs() <= 1e-12 * want.abs().max(1.0);
    let f = &summary["force_closure"][0];
    let ratio = 300.0 / 960.0;
    assert!(close(&f["ratio"], ratio), "{f}");
    let (fc_lo, fc_hi) = wilson(300, 960);
    assert!(close(&f["ci95"][0], fc_lo) && close(&f["ci95"][1], fc_hi), "{f}");
    assert_eq!(f["candidates_for_999"].as_u64(), candidates_needed(ratio, 0.999));
    assert_eq!(f["undecided"].as_u64(), Some(40));
    let q = &summary["quality"][0];
    let p = 200.0 / 750.0;
    assert!(close(&q["p_better"], p), "{q}");
    let (lo, hi) = wilson(200, 750);
    assert!(close(&q["ci95"][0], lo) && close(&q["ci95"][1], hi), "{q}");
    assert_eq!(q["candidates_for_999"].as_u64(), candidates_needed(p, 0.999));
    assert!(close(&q["human_q"], 0.175), "{q}");
    assert!(close(&q["mean_bound_width"], 2e-3), "{q}");
    assert_eq!((q["grasps"].as_u64(), q["drawn"].as_u64(), q["undecided"].as_u64()), (Some(800), Some(5000), Some(50)));
    // The Markdown table shows the same ratio and interval.
    let md = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    // ⌈ln 0.001 / ln(1 − 0.3125)⌉ = ⌈18.43⌉ candidates at k = 3, ⌈9.97⌉ at k = 4 (p = 1/2).
    let (lo4, hi4) = wilson(500, 1000);
    let row = format!(
        "| cube | {:.2} % ({:.2}–{:.2}) | 19 | 50.00 % ({:.2}–{:.2}) | 10 |",
        100.0 * ratio,
        100.0 * fc_lo,
        100.0 * fc_hi,
        100.0 * lo4,
        100.0 * hi4
    );
    assert!(md.contains(&row), "{row} not in\n{md}");
    // The histogram CSV's density integrates to 1: count / (total · bin width).
    let csv = std::fs::read_to_string(dir.join("quality_histograms.csv")).unwrap();
    let width = Q_MAX / BINS as f64;
    for (bin, n) in [(3, 500), (40, 300)] {
        let line = format!(
            "cube,{:.6},{:.6},{n},{:.6}",
            bin as f64 * width,
            (bin + 1) as f64 * width,
            n as f64 / (800.0 * width)
        );
        assert!(csv.lines().any(|l| l == line), "{line}");
    }
    check_figures(&dir, [ratio, 0.5], [(fc_lo, fc_hi), wilson(500, 1000)]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The SVG elements `<tag …/>` with their attributes.
fn svg_elements(svg: &str, tag: &str) -> Vec<std::collections::HashMap<String, String>> {
    svg.split(&format!("<{tag} "))
        .skip(1)
        .map(|rest| {
            let body = &rest[..rest.find("/>").unwrap()];
            body.split("\" ")
                .filter_map(|kv| kv.trim().split_once("=\""))
                .map(|(k, v)| (k.to_string(), v.trim_end_matches('"').to_string()))
                .collect()
        })
        .collect()
}

/// A polyline's points, flattened: x₀, y₀, x₁, y₁, …
fn points(text: &str) -> Vec<f64> {
    text.split([' ', ',']).filter(|t| !t.is_empty()).map(|t| t.parse().unwrap()).collect()
}

/// The `x` of every SVG text element that reads `text`.
fn text_positions(svg: &str, text: &str) -> Vec<f64> {
    svg.split("<text ")
        .skip(1)
        .filter(|t| t.contains(&format!(">\n{text}\n</text>")))
        .map(|t| t.split("x=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap())
        .collect()
}

/// A chart's frame read back from its SVG: the ends of its axis lines (the first long
/// vertical and horizontal black strokes of width 1), as `(left, right, bottom, top)` in
/// pixels.
fn axis_lines(svg: &str) -> (f64, f64, f64, f64) {
    let lines: Vec<Vec<f64>> = svg_elements(svg, "polyline")
        .into_iter()
        .filter(|l| l["stroke"] == "#000000" && l["stroke-width"] == "1")
        .map(|l| points(&l["points"]))
        .filter(|p| p.len() == 4)
        .collect();
    let y = lines.iter().find(|p| p[0] == p[2] && (p[1] - p[3]).abs() > 100.0).unwrap();
    let x = lines.iter().find(|p| p[1] == p[3] && (p[0] - p[2]).abs() > 100.0).unwrap();
    (x[0].min(x[2]), x[0].max(x[2]), y[1].max(y[3]), y[1].min(y[3]))
}

/// The value at a pixel along an axis, from its numbered tick labels: the y axis's are
/// right-aligned (placed by `y`), the x axis's centred (placed by `x`).
fn tick_value(svg: &str, y_axis: bool, px: f64) -> f64 {
    let (anchor, at) = if y_axis { ("end", "y") } else { ("middle", "x") };
    let ticks: Vec<(f64, f64)> = svg
        .split("<text ")
        .skip(1)
        .filter_map(|t| {
            let (head, rest) = t.split_once('>')?;
            let value: f64 = rest.split("</text>").next()?.trim().parse().ok()?;
            let attr = |k: &str| head.split(&format!("{k}=\"")).nth(1)?.split('"').next();
            if attr("text-anchor")? != anchor {
                return None;
            }
            Some((attr(at)?.parse().ok()?, value))
        })
        .collect();
    assert!(ticks.len() >= 2, "{ticks:?}");
    let ((p0, v0), (p1, v1)) = (ticks[0], ticks[ticks.len() - 1]);
    v0 + (px - p0) * (v1 - v0) / (p1 - p0)
}

/// The figures of `the_summary_rows_are_the_counts_ratios`' made-up cells, read back from
/// their SVG (pixels are whole, so each check allows a pixel or two):
/// - fig. 6.14: the k = 3 and k = 4 bars, left to right, on one baseline, with heights in
///   the ratio of their force-closure ratios, each one's 95 % interval drawn over it, and
///   the object's name once under them;
/// - fig. 6.15: the histogram's two bins (3 and 40) with heights 500 : 300, 37 bin widths
///   apart, and the human grasp's line at Q = 0.175 between them;
/// - both figures' layout, read from their axis lines and tick labels: where the bars sit
///   in their slot and what their tops read, the density scale, the axes' ranges, the
///   legends' swatches and the height of a row of panels.
fn check_figures(dir: &Path, ratios: [f64; 2], intervals: [(f64, f64); 2]) {
    let svg = std::fs::read_to_string(dir.join("fig6_14_force_closure.svg")).unwrap();
    let rects = svg_elements(&svg, "rect");
    let num = |e: &std::collections::HashMap<String, String>, k: &str| e[k].parse::<f64>().unwrap();
    // The bars are wide; the legend's swatches are 14 px.
    let bar = |fill: &str| {
        let bars: Vec<_> = rects.iter().filter(|r| r["fill"] == fill && num(r, "width") > 50.0).collect();
        assert_eq!(bars.len(), 1, "{fill}: {bars:?}");
        let r = bars[0];
        (num(r, "x"), num(r, "x") + num(r, "width"), num(r, "y"), num(r, "y") + num(r, "height"))
    };
    let (b3, b4) = (bar("#1F77B4"), bar("#FF7F0E"));
    assert!(b3.1 <= b4.0 && (b3.3 - b4.3).abs() <= 1.0, "{b3:?} {b4:?}");
    let (h3, h4) = (b3.3 - b3.2, b4.3 - b4.2);
    assert!((h3 / h4 - ratios[0] / ratios[1]).abs() < 2.0 / h4, "{h3} : {h4}");
    let lines = svg_elements(&svg, "polyline");
    for (((x0, x1, top, bottom), &(lo, hi)), ratio) in [b3, b4].into_iter().zip(&intervals).zip(ratios) {
        let px = (bottom - top) / ratio;
        let found = lines.iter().any(|l| {
            let p = points(&l["points"]);
            l["stroke"] == "#000000"
                && p.len() == 4
                && p[0] == p[2]
                && p[0] > x0
                && p[0] < x1
                && (bottom - p[1] - lo * px).abs() <= 2.0
                && (bottom - p[3] - hi * px).abs() <= 2.0
        });
        assert!(found, "no interval {lo}–{hi} over the bar at {x0}–{x1}");
    }
    // The object's name labels its group of bars once, centred under it.
    let labels = text_positions(&svg, "cube");
    assert!(labels.len() == 1 && labels[0] > b3.0 && labels[0] < b4.1, "{labels:?} under {b3:?} {b4:?}");
    // The layout: the object's slot is the x axis (0 to 1); its bars start a tenth in,
    // each 0.4 of it apart and 0.9 of that wide; the y axis is in percent and reaches
    // 15 % above the highest interval; the legend's swatches are 14 × 12 px.
    let (left, right, _, top) = axis_lines(&svg);
    let slot = right - left;
    for (b, start) in [(b3, 0.1), (b4, 0.5)] {
        assert!((b.0 - left - start * slot).abs() <= 1.5 && (b.1 - b.0 - 0.36 * slot).abs() <= 1.5, "{b:?} in {slot}");
    }
    let percent_per_px = tick_value(&svg, true, 0.0) - tick_value(&svg, true, 1.0);
    for (b, ratio) in [(b3, ratios[0]), (b4, ratios[1])] {
        assert!((tick_value(&svg, true, b.2) - 100.0 * ratio).abs() <= 1.5 * percent_per_px, "{b:?}: {ratio}");
    }
    let highest = 100.0 * intervals[0].1.max(intervals[1].1);
    let y_top = tick_value(&svg, true, top);
    assert!(
        (y_top - 1.15 * highest).abs() <= 1.5 * percent_per_px,
        "the y axis ends at {y_top} %, not 1.15 × {highest}"
    );
    for fill in ["#1F77B4", "#FF7F0E"] {
        let swatches = rects.iter().filter(|r| r["fill"] == fill && r["width"] == "14" && r["height"] == "12").count();
        assert_eq!(swatches, 1, "{fill}");
    }

    let svg = std::fs::read_to_string(dir.join("fig6_15_quality.svg")).unwrap();
    let bins: Vec<_> = svg_elements(&svg, "rect")
        .into_iter()
        .filter(|r| r["fill"] == "#1F77B4" && r["opacity"] != "1")
        .map(|r| (num(&r, "x"), num(&r, "width"), num(&r, "height")))
        .collect();
    assert_eq!(bins.len(), 2, "{bins:?}");
    let (a, b) = (bins[0], bins[1]);
    assert!((a.2 / b.2 - 5.0 / 3.0).abs() < 2.0 / b.2, "{a:?} {b:?}");
    let bin_px = (b.0 - a.0) / 37.0;
    assert!((a.1 - bin_px).abs() <= 1.0 && (b.1 - bin_px).abs() <= 1.0, "{a:?} {b:?}");
    // The human grasp's line is vertical; its legend swatch is horizontal.
    let vertical: Vec<f64> = svg_elements(&svg, "polyline")
        .into_iter()
        .filter(|l| l["stroke"] == "#D62728" && l["stroke-width"] == "3")
        .map(|l| points(&l["points"]))
        .filter(|p| p.len() == 4 && p[0] == p[2])
        .map(|p| p[0])
        .collect();
    assert_eq!(vertical.len(), 1, "{vertical:?}");
    let x = vertical[0];
    let expected = a.0 + (0.175 / (Q_MAX / BINS as f64) - 3.0) * bin_px;
    assert!((x - expected).abs() <= 2.0, "the human line at {x} px, not {expected}");
    // The layout: the bins' heights are densities of unit area, n / (800 · bin width),
    // the y axis reaching 10 % above the highest; the x axis runs from 0 to the end of the
    // last bin, or to 1.1 times the human grasp's Q if that is farther; one row of
    // panels is 330 px high; the legend's swatch is 12 × 10 px.
    let width = Q_MAX / BINS as f64;
    let (left, right, bottom, top) = axis_lines(&svg);
    let per_px = tick_value(&svg, true, 0.0) - tick_value(&svg, true, 1.0);
    let highest = 500.0 / (800.0 * width);
    let bin_top = tick_value(&svg, true, bottom - a.2);
    assert!((bin_top - highest).abs() <= 1.5 * per_px, "the highest bin at {bin_top}, not {highest}");
    let y_top = tick_value(&svg, true, top);
    assert!((y_top - 1.1 * highest).abs() <= 1.5 * per_px, "the y axis ends at {y_top}, not 1.1 × {highest}");
    let q_per_px = tick_value(&svg, false, 1.0) - tick_value(&svg, false, 0.0);
    assert!(tick_value(&svg, false, left).abs() <= 1.5 * q_per_px);
    let x_end = tick_value(&svg, false, right);
    let expected = (41.0 * width).clamp(1.1 * 0.175, Q_MAX);
    assert!((x_end - expected).abs() <= 1.5 * q_per_px, "the x axis ends at {x_end}, not {expected}");
    assert!(svg.contains(r#"<svg width="1200" height="330""#));
    let swatch = |r: &&std::collections::HashMap<String, String>| r["width"] == "12" && r["height"] == "10";
    assert_eq!(svg_elements(&svg, "rect").iter().filter(|r| r["fill"] == "#1F77B4").filter(swatch).count(), 1);
}

/// One chunk of each kind against a recount made here, grasp by grasp, from the same
/// seeded draws but with other evaluations. Force closure is decided by the exact sphere
/// measure run to a value (rel. 10⁻⁶), not by the force-closure goal. Each Q_BF(OWS) is
/// measured to rel. 10⁻⁹, with no histogram goal.
/// - The force-closure counts must be equal.
/// - The better-than-human count must be equal, except for tight values that straddle
///   the threshold.
/// - A chunk value's bounds hold the tight one and are narrower than `quality_rel_tol`
///   of it, or lie in one bin. So below each bin edge the two histograms' counts may
///   differ only by the tight values that close to that edge, and the widths sum to no
///   more than a bin or the tolerance per value.
/// - The real human grasp's interval is 10⁻⁶ wide, and no value of the chunk straddles
///   it. So the chunk is run again with a made-up interval that reaches down to the
///   30th percentile of the tight values, its midpoint just above the median value:
///   every value in it is refined against the midpoint, and the count must again be the
///   tight values' above it, with none left undecided.
/// - At a looser tolerance (0.2 instead of 10⁻²) the chunk's widths sum to more than
///   three times as much: the study's tolerance reaches the measure.
#[test]
fn a_chunk_is_the_grasp_by_grasp_count_of_its_draws() {
    let config = StudyConfig { samples: 300, ..small() };
    let mut object = PreparedObject::load(&objects_dir(), "cube", &config).unwrap();
    let friction = Friction::new(config.mu).unwrap();
    let reference = *object.ellipsoid.reference();
    let sphere = wrench::SphereEvaluator::new(friction, reference, wrench::Method::Exact)
        .unwrap()
        .with_config(QualityConfig { rel_tol: 1e-6, ..Default::default() });
    let n = config.chunk_len(0);
    let seeded = |kind: CellKind| ChaCha8Rng::seed_from_u64(object_seed(config.seed, "cube", kind.code(), 0));

    let kind = CellKind::ForceClosure { k: 3 };
    let chunk = object.run_chunk(kind, 0, &config);
    let mut rng = seeded(kind);
    let (mut fc, mut undecided) = (0, 0);
    for _ in 0..n {
        match sphere.try_quality(&object.draw(3, &mut rng)).map(|r| r.quality) {
            Ok(Quality::ForceClosure(_)) => fc += 1,
            Ok(Quality::NotForceClosure(_)) => {}
            _ => undecided += 1,
        }
    }
    assert!(fc > 0 && fc < n, "{fc} of {n}");
    assert_eq!((chunk.drawn, chunk.force_closure, chunk.undecided), (n, fc, undecided));

    let chunk = object.run_chunk(CellKind::Quality, 0, &config);
    let mut rng = seeded(CellKind::Quality);
    let tight = QualityConfig { rel_tol: 1e-9, ..Default::default() };
    let (mut drawn, mut bounds) = (0, Vec::new());
    while (bounds.len() as u64) < n {
        let g = object.draw(4, &mut rng);
        drawn += 1;
        match ows_quality(&g, friction, &object.ellipsoid, &tight).unwrap().quality {
            Quality::ForceClosure(b) => bounds.push(b),
            Quality::NotForceClosure(_) => {}
            Quality::Undecided(b) => panic!("draw {drawn}: undecided {b:?}"),
        }
    }
    let values: Vec<f64> = bounds.iter().map(|b| b.mid()).collect();
    assert_eq!((chunk.drawn, chunk.force_closure, chunk.undecided), (drawn, n, 0));
    // The chunk's better-than-human count against the tight values', for its human interval.
    let check_better = |chunk: &Counts, [h_lo, h_hi]: [f64; 2]| {
        let threshold = 0.5 * (h_lo + h_hi);
        let better = bounds.iter().filter(|b| b.lower > threshold).count() as u64;
        let straddling = bounds.iter().filter(|b| b.lower <= threshold && b.upper > threshold).count() as u64;
        assert!(better > 0 && better < n, "{better} of {n}");
        let settled = chunk.better_than_human + chunk.human_undecided;
        assert!(chunk.better_than_human.abs_diff(better) <= straddling && settled <= better + straddling, "{chunk:?}");
        assert!(chunk.human_undecided <= straddling, "{} undecided", chunk.human_undecided);
    };
    check_better(&chunk, object.human_quality());
    let width = Q_MAX / BINS as f64;
    let slack = 1.02 * config.quality_rel_tol;
    let mut below = 0;
    for edge in 1..BINS {
        let e = edge as f64 * width;
        below += chunk.histogram[edge - 1];
        let expected = values.iter().filter(|&&q| q < e).count() as u64;
        let near = values.iter().filter(|&&q| (q - e).abs() <= slack * q).count() as u64;
        assert!(below.abs_diff(expected) <= near, "edge {e}: {below} below, {expected} tight values, {near} near it");
    }
    // A value stops in one bin, or converged: its width is under a bin or the tolerance.
    let widest: f64 = values.iter().map(|q| (slack * q).max(width) * 1e12).sum();
    assert!(chunk.width_sum_pico > 0 && (chunk.width_sum_pico as f64) <= widest, "{}", chunk.width_sum_pico);

    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    // The midpoint 10⁻⁵ above the median value: only a refinement to the straddle's own
    // tolerance (10⁻⁹), not to the default one, settles that grasp as not better.
    let (lo, median) = (sorted[sorted.len() * 3 / 10], sorted[sorted.len() / 2]);
    let wide = [lo, 2.0 * median * (1.0 + 1e-5) - lo];
    let inside = values.iter().filter(|&&q| q > wide[0] && q < wide[1]).count();
    assert!(inside > 50, "{inside} values inside {wide:?}");
    object.human_q = wide;
    let again = object.run_chunk(CellKind::Quality, 0, &config);
    assert_eq!((again.drawn, again.force_closure, again.undecided), (drawn, n, 0));
    check_better(&again, wide);

    // The histogram's values stop at the study's tolerance: a looser one leaves them wider.
    let loose = object.run_chunk(CellKind::Quality, 0, &StudyConfig { quality_rel_tol: 0.2, ..config.clone() });
    assert!(
        loose.width_sum_pico > 3 * again.width_sum_pico,
        "{} against {}",
        loose.width_sum_pico,
        again.width_sum_pico
    );
}

/// The study's `ows_samples` is the OWS sample count its ellipsoid is built from, drawn
/// from the object's own seed: the prepared object's ellipsoid is the one rebuilt from
/// that many samples and no other, and the human grasp is measured against it.
#[test]
fn the_ellipsoid_is_built_from_the_configured_ows_samples() {
    let mesh = Mesh::load(objects_dir().join("cube.obj"), Default::default()).unwrap();
    let rebuilt = |samples: usize| {
        let mut rng = ChaCha8Rng::seed_from_u64(object_seed(1, "cube", 999, 0));
        let ows = ObjectWrenchSpace::sample(&mesh, &OwsConfig { samples, ..Default::default() }, &mut rng).unwrap();
        OwsEllipsoid::new(&ows, None).unwrap()
    };
    // Neither count is the OWS sampler's default of 5,000.
    let (few, more) = (rebuilt(200), rebuilt(800));
    assert_ne!(few, more, "the sample count shapes the ellipsoid");
    for (samples, expected) in [(200, few), (800, more)] {
        let config = StudyConfig { seed: 1, ows_samples: samples, ..small() };
        let object = PreparedObject::load(&objects_dir(), "cube", &config).unwrap();
        assert_eq!(object.ellipsoid, expected, "{samples} samples");
        let human = object.human.grasp().unwrap();
        let tight = QualityConfig { rel_tol: 1e-6, max_iterations: 20_000, ..Default::default() };
        let report = ows_quality(&human, Friction::new(config.mu).unwrap(), &expected, &tight).unwrap();
        let Quality::ForceClosure(b) = report.quality else { panic!("{:?}", report.quality) };
        assert_eq!(object.human_quality(), [b.lower, b.upper], "{samples} samples");
    }
}

/// The full study is the chapter's §6.5: 10⁶ candidates of 3, 4 and 5 contacts per
/// object at μ = 0.5 (figs. 6.14 and 6.15), over every bundled object, one shard. The
/// quick study is the same with 10³ candidates per cell.
#[test]
fn the_default_studies_are_the_chapters() {
    let full = StudyConfig::full();
    assert_eq!((full.samples, full.contacts.as_slice(), full.mu, full.shard), (1_000_000, &[3, 4, 5][..], 0.5, (0, 1)));
    for name in &full.objects {
        assert!(
            objects_dir().join(format!("{name}.obj")).exists()
                && objects_dir().join(format!("{name}.human.json")).exists(),
            "{name}"
        );
    }
    let mut bundled: Vec<String> = std::fs::read_dir(objects_dir())
        .unwrap()
        .filter_map(|e| e.unwrap().file_name().to_str()?.strip_suffix(".obj").map(String::from))
        .collect();
    bundled.sort();
    let mut studied = full.objects.clone();
    studied.sort();
    assert_eq!(studied, bundled);
    assert_eq!(StudyConfig::quick(), StudyConfig { samples: 1000, ..full });
}

/// Counts add field by field: histograms of different lengths add bin by bin into the
/// longer one, and the chunk lists merge sorted.
#[test]
fn counts_add_field_by_field() {
    // [drawn, force closure, undecided, better than human, human undecided, width sum].
    let made_up = |n: [u64; 6], histogram: &[u64], chunks: &[u64], cpu_seconds: f64| Counts {
        drawn: n[0],
        force_closure: n[1],
        undecided: n[2],
        histogram: histogram.to_vec(),
        better_than_human: n[3],
        human_undecided: n[4],
        width_sum_pico: n[5],
        chunks: chunks.to_vec(),
        cpu_seconds,
    };
    let a = made_up([10, 7, 1, 3, 2, 40], &[1, 2], &[4, 0], 0.5);
    let b = made_up([20, 11, 5, 6, 1, 100], &[10, 20, 30], &[2], 0.25);
    let sum = made_up([30, 18, 6, 9, 3, 140], &[11, 22, 30], &[0, 2, 4], 0.75);
    for (x, y) in [(&a, &b), (&b, &a)] {
        let mut total = x.clone();
        total.add(y);
        assert_eq!(total, sum);
    }
    let mut empty = Counts::default();
    empty.add(&b);
    assert_eq!(empty, b);
}

/// Every cell and chunk of an object draws from its own stream: the seeds of the
/// kinds a study can have, over a few chunks and two objects and master seeds, are all
/// distinct.
#[test]
fn every_cell_and_chunk_has_its_own_seed() {
    let kinds: Vec<CellKind> = (2..=12).map(|k| CellKind::ForceClosure { k }).chain([CellKind::Quality]).collect();
    let mut seeds = std::collections::HashSet::new();
    for seed in [1, 2] {
        for name in ["cube", "cone"] {
            for kind in &kinds {
                for chunk in 0..4 {
                    assert!(
                        seeds.insert(object_seed(seed, name, kind.code(), chunk)),
                        "{seed} {name} {kind:?} {chunk}"
                    );
                }
            }
        }
    }
    // The OWS samples (code 999) draw from a stream of their own too.
    assert!(seeds.insert(object_seed(1, "cube", 999, 0)));
}

/// The seeds are value-stable, so that a study is reproducible from its master seed on
/// any platform: FNV-1a of the object's name (checked here against its published test
/// vectors), mixed with the seed, cell and chunk, through SplitMix64's output function
/// (whose first outputs from seed 0, at the states γ and 2γ, are published).
#[test]
fn object_seeds_are_fnv_1a_and_splitmix64() {
    let fnv = |s: &str| s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    assert_eq!(
        [fnv(""), fnv("a"), fnv("foobar")],
        [0xcbf2_9ce4_8422_2325, 0xaf63_dc4c_8601_ec8c, 0x8594_4171_f739_67e8]
    );
    const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;
    const CHUNK_MIX: u64 = 0xbf58_476d_1ce4_e5b9;
    let (first, second) = (0xe220_a839_7b1d_cdaf, 0x6e78_9e6a_a1b9_65f4);
    for name in ["cube", "mug"] {
        // Master seeds that cancel the name's hash, so that the mixed state is γ or 2γ.
        let h = fnv(name).rotate_left(17);
        assert_eq!(object_seed(h, name, 1, 0), first, "{name}");
        assert_eq!(object_seed(h, name, 2, 0), second, "{name}");
        assert_eq!(object_seed(h ^ CHUNK_MIX ^ GAMMA, name, 0, 1), first, "{name}");
        let two = |x: u64| x.wrapping_mul(2);
        assert_eq!(object_seed(h ^ two(CHUNK_MIX) ^ two(GAMMA), name, 0, 2), second, "{name}");
        assert_eq!(object_seed(h ^ two(GAMMA) ^ 3u64.wrapping_mul(GAMMA), name, 3, 0), second, "{name}");
    }
}

/// Contact placement on the 60 mm cube standing on z = 0, against its closed form: an
/// axis ray at azimuth θ (|θ| ≤ 45°) leaves through the face x = 30 mm at y = 30 mm ·
/// tan θ, with normal +x, and a ray from below at distance d along azimuth φ meets the
/// bottom at (d cos φ, d sin φ, 0), with normal −z.
#[test]
fn contacts_are_placed_where_the_rays_meet_the_cube() {
    let mesh = Mesh::load(objects_dir().join("cube.obj"), Default::default()).unwrap();
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12);
    for (deg, z) in [(0.0, 0.03), (30.0, 0.01), (-40.0, 0.05)] {
        let (p, n) = human::place(&mesh, deg, z).unwrap();
        let y = 0.03 * f64::to_radians(deg).tan();
        assert!(close(p, [0.03, y, z]) && close(n, [1.0, 0.0, 0.0]), "{deg}°: {p:?} {n:?}");
    }
    // At 90° the ray leaves through y = 30 mm.
    let (p, n) = human::place(&mesh, 90.0, 0.02).unwrap();
    assert!(close(p, [0.0, 0.03, 0.02]) && close(n, [0.0, 1.0, 0.0]), "{p:?} {n:?}");
    for (deg, d) in [(90.0, 0.01), (30.0, 0.02), (200.0, 0.015)] {
        let (p, n) = human::place(&mesh, deg, -d).unwrap();
        let a = f64::to_radians(deg);
        assert!(close(p, [d * a.cos(), d * a.sin(), 0.0]) && close(n, [0.0, 0.0, -1.0]), "{deg}°: {p:?} {n:?}");
    }
    // A ray that misses the object places nothing.
    assert_eq!(human::place(&mesh, 0.0, 0.1), None);
    assert_eq!(human::place(&mesh, 0.0, -0.05), None);
}

/// Fig. 6.14 with three objects: each object's name labels its own slot of the x axis,
/// once and at the slot's middle, and its bar starts a tenth into that slot.
#[test]
fn each_object_labels_its_own_slot_of_fig_6_14() {
    let objects = ["cube", "sphere", "torus"];
    let cells: Vec<Cell> = objects
        .iter()
        .enumerate()
        .map(|(i, o)| Cell {
            object: (*o).into(),
            kind: CellKind::ForceClosure { k: 3 },
            counts: Counts { drawn: 1000, force_closure: 200 + 100 * i as u64, chunks: vec![0], ..Default::default() },
            human: None,
            human_type: None,
            wall_seconds: 1.0,
        })
        .collect();
    let dir = tmp("three-objects");
    std::fs::create_dir_all(&dir).unwrap();
    let config = StudyConfig {
        objects: objects.iter().map(|o| o.to_string()).collect(),
        contacts: vec![3],
        ..StudyConfig::quick()
    };
    write_outputs(&dir, &config, &cells).unwrap();
    let svg = std::fs::read_to_string(dir.join("fig6_14_force_closure.svg")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let (left, right, _, _) = axis_lines(&svg);
    let slot = (right - left) / 3.0;
    let bars: Vec<f64> = svg_elements(&svg, "rect")
        .iter()
        .filter(|r| r["fill"] == "#1F77B4" && r["width"].parse::<f64>().unwrap() > 50.0)
        .map(|r| r["x"].parse().unwrap())
        .collect();
    assert_eq!(bars.len(), 3, "{bars:?}");
    for (i, name) in objects.iter().enumerate() {
        let at = text_positions(&svg, name);
        let middle = left + (i as f64 + 0.5) * slot;
        assert!(at.len() == 1 && (at[0] - middle).abs() <= 1.5, "{name} at {at:?}, not {middle}");
        assert!((bars[i] - left - (i as f64 + 0.1) * slot).abs() <= 1.5, "{name}'s bar at {}", bars[i]);
    }
}
