//! `grasp plan`: argument helpers and the summary table.

use planner::{Plan, Setup};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Parses `2s`, `500ms`, `1.5` (seconds) or `1m`; refuses zero, negative and non-finite.
pub fn parse_duration(text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let (number, unit) = match t.find(|c: char| c.is_ascii_alphabetic()) {
        Some(i) => t.split_at(i),
        None => (t, "s"),
    };
    let v: f64 =
        number.trim().parse().map_err(|_| format!("time limit {text:?}: not a number with a unit (2s, 500ms, 1m)"))?;
    let seconds = match unit {
        "ms" => v / 1e3,
        "s" => v,
        "m" | "min" => v * 60.0,
        _ => return Err(format!("time limit {text:?}: unknown unit {unit:?} (use ms, s or m)")),
    };
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(format!("time limit {text:?} must be positive"));
    }
    Ok(Duration::from_secs_f64(seconds))
}

/// A bundled default path: as given when it exists (relative to the working directory),
/// else relative to the workspace the binary was built in.
pub fn bundled(path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.exists() {
        return p.to_path_buf();
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path);
    if root.exists() { root } else { p.to_path_buf() }
}

/// The human-like grasp file next to an object: `objects/glass.obj` → `objects/glass.human.json`.
pub fn human_file(object: &Path) -> PathBuf {
    let stem = object.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    object.with_file_name(format!("{stem}.human.json"))
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1e3)
}

/// The summary table: stage counts and times, the best qualities and the time to the
/// first grasp.
pub fn summary(setup: &Setup, stages_built: Duration, plan: &Plan) -> String {
    let mut out = String::new();
    out += &format!(
        "hand {} ({} fingers), object {} ({} triangles), mu {}, tws {}, threshold Q > {:.4}{}\n",
        setup.hand.name,
        setup.hand.fingers.len(),
        setup.object_path.display(),
        setup.mesh.triangles().len(),
        setup.friction.mu(),
        setup.options.tws.name(),
        setup.min_quality,
        match &setup.human {
            Some(h) => format!(" (human-like grasp: Q in [{:.4}, {:.4}])", h.quality.lower, h.quality.upper),
            None => String::new(),
        }
    );
    out += &format!(
        "setup {} (loading, OWS ellipsoid, edges, collider), stages {} (the hand's postures)\n\n",
        ms(setup.elapsed),
        ms(stages_built)
    );
    out += &format!(
        "{:<14} {:>9} {:>9} {:>9} {:>11} {:>10}\n",
        "stage", "tried", "passed", "rejected", "cpu time", "per try"
    );
    for s in &plan.stages {
        let per = if s.tried > 0 { s.seconds / s.tried as f64 * 1e6 } else { 0.0 };
        out += &format!(
            "{:<14} {:>9} {:>9} {:>8.1}% {:>8.1} ms {:>7.0} µs\n",
            s.name,
            s.tried,
            s.passed,
            100.0 * s.rejection_rate(),
            s.seconds * 1e3,
            per
        );
    }
    out += &format!(
        "\n{} candidates in {} (stopped on {}); first grasp after {}\n",
        plan.candidates,
        ms(plan.elapsed),
        plan.stop.name(),
        plan.time_to_first.map_or("—".into(), ms)
    );
    for (rank, g) in plan.grasps.iter().enumerate() {
        let c = &g.configuration;
        let fingers: Vec<&str> = c.assignment.iter().map(|&f| setup.hand.fingers[f].spec.name.as_str()).collect();
        out += &format!(
            "#{rank:<2} Q in [{:.4}, {:.4}]  candidate {:>6}  IK miss {:.3} mm, tip {:.1}°  fingers {}\n",
            g.quality.lower,
            g.quality.upper,
            g.candidate,
            c.position_residual * 1e3,
            c.normal_residual.to_degrees(),
            fingers.join(",")
        );
    }
    if let Some(d) = plan.diagnosis() {
        out += &format!("{d}\n");
    }
    out
}
