//! Run outputs: cell files, CSV, the JSON summary, the Markdown table and the figures;
//! and the merge of sharded partial results.

use crate::{BINS, Cell, CellKind, Counts, Error, Q_MAX, StudyConfig, candidates_needed, io, wilson};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub(crate) fn write_json(path: &Path, value: &impl Serialize) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value).expect("serialisable") + "\n";
    // Write then rename, so that an interrupted run never leaves half a cell file.
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

pub(crate) fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, Error> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    serde_json::from_str(&text).map_err(|e| Error::Parse { path: path.display().to_string(), message: e.to_string() })
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(io(path))
}

/// The force-closure figures of a cell.
#[derive(Debug, Clone, Serialize)]
struct FcRow {
    object: String,
    k: usize,
    drawn: u64,
    force_closure: u64,
    undecided: u64,
    ratio: f64,
    ci95: (f64, f64),
    candidates_for_999: Option<u64>,
}

#[derive(Debug, Clone, Serialize)]
struct QualityRow {
    object: String,
    grasp_type: String,
    human_q: f64,
    grasps: u64,
    drawn: u64,
    better: u64,
    undecided: u64,
    p_better: f64,
    ci95: (f64, f64),
    candidates_for_999: Option<u64>,
    mean_bound_width: f64,
}

fn fc_row(c: &Cell, k: usize) -> FcRow {
    let n = c.counts.drawn - c.counts.undecided;
    let ratio = if n == 0 { 0.0 } else { c.counts.force_closure as f64 / n as f64 };
    FcRow {
        object: c.object.clone(),
        k,
        drawn: c.counts.drawn,
        force_closure: c.counts.force_closure,
        undecided: c.counts.undecided,
        ratio,
        ci95: wilson(c.counts.force_closure, n),
        candidates_for_999: candidates_needed(ratio, 0.999),
    }
}

fn quality_row(c: &Cell) -> QualityRow {
    let grasps = c.counts.force_closure;
    let n = grasps - c.counts.human_undecided;
    let p = if n == 0 { 0.0 } else { c.counts.better_than_human as f64 / n as f64 };
    QualityRow {
        object: c.object.clone(),
        grasp_type: c.human_type.clone().unwrap_or_default(),
        human_q: c.human.map_or(f64::NAN, |h| 0.5 * (h[0] + h[1])),
        grasps,
        drawn: c.counts.drawn,
        better: c.counts.better_than_human,
        undecided: c.counts.human_undecided,
        p_better: p,
        ci95: wilson(c.counts.better_than_human, n),
        candidates_for_999: candidates_needed(p, 0.999),
        mean_bound_width: if grasps == 0 { 0.0 } else { c.counts.width_sum_pico as f64 * 1e-12 / grasps as f64 },
    }
}

/// Writes the CSVs, `summary.json`, `summary.md` and the figures of a run.
pub fn write_outputs(dir: &Path, config: &StudyConfig, cells: &[Cell]) -> Result<(), Error> {
    let fc: Vec<FcRow> = cells
        .iter()
        .filter_map(|c| match c.kind {
            CellKind::ForceClosure { k } => Some(fc_row(c, k)),
            CellKind::Quality => None,
        })
        .collect();
    let quality: Vec<(QualityRow, &Cell)> =
        cells.iter().filter(|c| c.kind == CellKind::Quality).map(|c| (quality_row(c), c)).collect();

    let mut csv =
        String::from("object,k,drawn,force_closure,undecided,ratio,ci95_low,ci95_high,candidates_for_99.9%\n");
    for r in &fc {
        let need = r.candidates_for_999.map_or(String::new(), |n| n.to_string());
        writeln!(
            csv,
            "{},{},{},{},{},{:.6},{:.6},{:.6},{need}",
            r.object, r.k, r.drawn, r.force_closure, r.undecided, r.ratio, r.ci95.0, r.ci95.1
        )
        .unwrap();
    }
    write(&dir.join("fc_ratio.csv"), &csv)?;

    let mut csv = String::from("object,bin_low,bin_high,count,density\n");
    for (_, c) in &quality {
        let total: u64 = c.counts.histogram.iter().sum();
        let width = Q_MAX / BINS as f64;
        for (i, &n) in c.counts.histogram.iter().enumerate() {
            let density = if total == 0 { 0.0 } else { n as f64 / (total as f64 * width) };
            writeln!(csv, "{},{:.6},{:.6},{n},{density:.6}", c.object, i as f64 * width, (i + 1) as f64 * width)
                .unwrap();
        }
    }
    write(&dir.join("quality_histograms.csv"), &csv)?;

    let mut csv = String::from(
        "object,grasp_type,human_q,grasps,better,undecided,p_better,ci95_low,ci95_high,candidates_for_99.9%\n",
    );
    for (r, _) in &quality {
        let need = r.candidates_for_999.map_or(String::new(), |n| n.to_string());
        writeln!(
            csv,
            "{},\"{}\",{:.6},{},{},{},{:.6},{:.6},{:.6},{need}",
            r.object, r.grasp_type, r.human_q, r.grasps, r.better, r.undecided, r.p_better, r.ci95.0, r.ci95.1
        )
        .unwrap();
    }
    write(&dir.join("quality_vs_human.csv"), &csv)?;

    #[derive(Serialize)]
    struct Timing<'a> {
        object: &'a str,
        cell: String,
        wall_seconds: f64,
        cpu_seconds: f64,
        drawn: u64,
    }
    #[derive(Serialize)]
    struct Summary<'a> {
        config: &'a StudyConfig,
        versions: serde_json::Value,
        chunk: u64,
        bins: usize,
        q_max: f64,
        force_closure: &'a [FcRow],
        quality: Vec<&'a QualityRow>,
        timings: Vec<Timing<'a>>,
        total_wall_seconds: f64,
    }
    let summary = Summary {
        config,
        versions: serde_json::json!({ "stats": env!("CARGO_PKG_VERSION") }),
        chunk: crate::CHUNK,
        bins: BINS,
        q_max: Q_MAX,
        force_closure: &fc,
        quality: quality.iter().map(|(r, _)| r).collect(),
        timings: cells
            .iter()
            .map(|c| Timing {
                object: &c.object,
                cell: c.kind.tag(),
                wall_seconds: c.wall_seconds,
                cpu_seconds: c.counts.cpu_seconds,
                drawn: c.counts.drawn,
            })
            .collect(),
        total_wall_seconds: cells.iter().map(|c| c.wall_seconds).sum(),
    };
    write_json(&dir.join("summary.json"), &summary)?;

    let mut md = String::new();
    writeln!(md, "# Grasp statistics (chapter §6.5)\n").unwrap();
    writeln!(
        md,
        "μ = {}, {} samples per cell, seed {}, shard {}/{}.\n",
        config.mu, config.samples, config.seed, config.shard.0, config.shard.1
    )
    .unwrap();
    writeln!(md, "## Force-closure ratio (fig. 6.14)\n").unwrap();
    let ks: Vec<usize> = config.contacts.clone();
    let mut header = String::from("| object |");
    let mut rule = String::from("|---|");
    for k in &ks {
        write!(header, " k = {k}: ratio (95 % CI) | candidates for 99.9 % |").unwrap();
        rule.push_str("---|---|");
    }
    writeln!(md, "{header}\n{rule}").unwrap();
    for o in &config.objects {
        let mut line = format!("| {o} |");
        for k in &ks {
            match fc.iter().find(|r| &r.object == o && r.k == *k) {
                Some(r) => write!(
                    line,
                    " {:.2} % ({:.2}–{:.2}) | {} |",
                    100.0 * r.ratio,
                    100.0 * r.ci95.0,
                    100.0 * r.ci95.1,
                    r.candidates_for_999.map_or("—".into(), |n| n.to_string())
                )
                .unwrap(),
                None => line.push_str(" — | — |"),
            }
        }
        writeln!(md, "{line}").unwrap();
    }
    writeln!(md, "\n## Q_BF(OWS) of force-closure 4-contact grasps against the human-like grasp (fig. 6.15)\n")
        .unwrap();
    writeln!(md, "| object | human grasp | Q_human | P(Q > Q_human) (95 % CI) | candidates for 99.9 % | undecided |\n|---|---|---|---|---|---|").unwrap();
    for (r, _) in &quality {
        writeln!(
            md,
            "| {} | {} | {:.4} | {:.2} % ({:.2}–{:.2}) | {} | {} |",
            r.object,
            r.grasp_type,
            r.human_q,
            100.0 * r.p_better,
            100.0 * r.ci95.0,
            100.0 * r.ci95.1,
            r.candidates_for_999.map_or("—".into(), |n| n.to_string()),
            r.undecided
        )
        .unwrap();
    }
    write(&dir.join("summary.md"), &md)?;

    crate::plot::fig_6_14(
        dir,
        config,
        &fc.iter().map(|r| (r.object.clone(), r.k, r.ratio, r.ci95)).collect::<Vec<_>>(),
    )?;
    let hists: Vec<(String, Vec<u64>, f64)> =
        quality.iter().map(|(r, c)| (c.object.clone(), c.counts.histogram.clone(), r.human_q)).collect();
    crate::plot::fig_6_15(dir, &hists)?;
    Ok(())
}

/// Merges the partial runs in `dirs` (shards of one study) into `out`: counts and
/// histograms add; a chunk computed twice, or a missing one, is an error.
pub fn merge_dirs(dirs: &[PathBuf], out: &Path) -> Result<Vec<Cell>, Error> {
    let Some(first) = dirs.first() else { return Err(Error::Merge { message: "no directories given".into() }) };
    let mut config: StudyConfig = read_json(&first.join("config.json"))?;
    for d in &dirs[1..] {
        let c: StudyConfig = read_json(&d.join("config.json"))?;
        if (StudyConfig { shard: config.shard, ..c.clone() }) != config {
            return Err(Error::Merge {
                message: format!("{} has other parameters than {}", d.display(), first.display()),
            });
        }
    }
    config.shard = (0, 1);
    let mut merged: Vec<Cell> = Vec::new();
    for (object, kind) in crate::cells(&config) {
        let mut cell: Option<Cell> = None;
        for d in dirs {
            let path = crate::cell_path(d, &object, kind);
            if !path.exists() {
                continue;
            }
            let part: Cell = read_json(&path)?;
            match cell.as_mut() {
                None => cell = Some(part),
                Some(c) => {
                    if let Some(dup) = part.counts.chunks.iter().find(|x| c.counts.chunks.contains(x)) {
                        return Err(Error::Merge {
                            message: format!("{object} {}: chunk {dup} appears twice", kind.tag()),
                        });
                    }
                    c.counts.add(&part.counts);
                    c.wall_seconds += part.wall_seconds;
                }
            }
        }
        let Some(cell) = cell else {
            return Err(Error::Merge { message: format!("{object} {}: no shard has this cell", kind.tag()) });
        };
        if cell.counts.chunks != config.chunks() {
            return Err(Error::Merge {
                message: format!(
                    "{object} {}: {} of {} chunks present",
                    kind.tag(),
                    cell.counts.chunks.len(),
                    config.chunks().len()
                ),
            });
        }
        merged.push(cell);
    }
    std::fs::create_dir_all(out.join("cells")).map_err(io(out))?;
    write_json(&out.join("config.json"), &config)?;
    for c in &merged {
        write_json(&crate::cell_path(out, &c.object, c.kind), c)?;
    }
    write_outputs(out, &config, &merged)?;
    Ok(merged)
}

impl Counts {
    /// The counts without the timings, for comparing runs.
    pub fn without_timings(&self) -> Counts {
        Counts { cpu_seconds: 0.0, ..self.clone() }
    }
}
