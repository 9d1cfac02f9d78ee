//! The statistical studies of chapter §6.5 (figs. 6.14 and 6.15), behind
//! `cargo xtask stats`.
//!
//! - **Force-closure ratio:** for each object and k, draw k contacts uniformly by surface
//!   area and decide force closure exactly (μ = 0.5 by default).
//! - **Quality distribution:** for each object, draw force-closure 4-contact grasps and
//!   measure Q_BF against the object's OWS ellipsoid (§6.4); histogram it and compare
//!   with the object's human-like grasp (`objects/<name>.human.json`).
//!
//! Work is split into chunks of [`CHUNK`] candidates. Chunk `c` of a cell draws from its
//! own ChaCha8 stream seeded by `(seed, object, cell, c)`, so that the result does not
//! depend on the thread count, and a shard `i/N` takes the chunks with `c mod N = i`.
//! Counts and histograms add, so merging shards gives exactly the unsharded result.

pub mod human;
mod plot;
mod report;

pub use human::{HumanContact, HumanGrasp};
pub use report::{merge_dirs, write_outputs};

use grasp::{Contact, Friction, Grasp, Quality};
use object::{Mesh, SurfaceSampler};
use ows_ellipsoid::{ObjectWrenchSpace, OwsConfig, OwsEllipsoid, ows_quality};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use wrench::{Goal, QualityConfig};

/// Candidates per chunk: the unit of seeding, sharding and resuming.
pub const CHUNK: u64 = 1000;

/// Histogram bins of Q_BF(OWS) over `[0, Q_MAX)`; values at or above go to the last bin.
pub const BINS: usize = 400;

/// Upper end of the histogram range (dimensionless: Q_BF(OWS) is the scale `k` of the
/// largest `k · E` inside the GWS, E the OWS ellipsoid of unit disturbance forces).
pub const Q_MAX: f64 = 2.0;

/// The errors of a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// A bad option value.
    #[error("option {option}: {message}")]
    Option { option: &'static str, message: String },
    /// A malformed input or partial-result file.
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    /// An object could not be prepared.
    #[error("object {name}: {message}")]
    Object { name: String, message: String },
    /// Partial results that cannot be merged.
    #[error("cannot merge: {message}")]
    Merge { message: String },
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.display().to_string(), source }
}

/// The study's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyConfig {
    /// Object names; each is `objects/<name>.obj` with `objects/<name>.human.json`.
    pub objects: Vec<String>,
    /// Contact counts of the force-closure study.
    pub contacts: Vec<usize>,
    /// Friction coefficient.
    pub mu: f64,
    /// Candidates per cell.
    pub samples: u64,
    /// Master seed.
    pub seed: u64,
    /// Relative tolerance of each Q_BF value in the quality study (the histogram's; the
    /// comparison with the human grasp is settled exactly whatever this is).
    pub quality_rel_tol: f64,
    /// Surface samples of the OWS.
    pub ows_samples: usize,
    /// This run's shard `(i, n)`: chunks with `c mod n = i`.
    pub shard: (u64, u64),
}

impl StudyConfig {
    /// The chapter's objects and the other bundled ones.
    pub const DEFAULT_OBJECTS: [&'static str; 9] =
        ["sphere", "cube", "cylinder", "cone", "cone2", "glass", "bottle", "torus", "mug"];

    /// The full default study: 10⁶ samples per cell.
    pub fn full() -> Self {
        Self {
            objects: Self::DEFAULT_OBJECTS.iter().map(|s| s.to_string()).collect(),
            contacts: vec![3, 4, 5],
            mu: 0.5,
            samples: 1_000_000,
            seed: 1,
            quality_rel_tol: 1e-2,
            ows_samples: 5000,
            shard: (0, 1),
        }
    }

    /// A small run: 10³ samples per cell.
    pub fn quick() -> Self {
        Self { samples: 1000, ..Self::full() }
    }

    fn validate(&self) -> Result<(), Error> {
        let bad = |option, message: String| Err(Error::Option { option, message });
        if !(self.mu.is_finite() && self.mu > 0.0) {
            return bad("--mu", format!("must be positive, got {}", self.mu));
        }
        if self.samples == 0 {
            return bad("--samples", "must be at least 1".into());
        }
        if self.objects.is_empty() {
            return bad("--objects", "no objects".into());
        }
        if let Some(&k) = self.contacts.iter().find(|&&k| !(2..=12).contains(&k)) {
            return bad("--contacts", format!("{k} contacts: use 2 to 12"));
        }
        if self.shard.1 == 0 || self.shard.0 >= self.shard.1 {
            return bad("--shard", format!("{}/{} is not i/N with i < N", self.shard.0, self.shard.1));
        }
        if !(self.quality_rel_tol > 0.0 && self.quality_rel_tol < 1.0) {
            return bad("--quality-rel-tol", format!("must lie in (0, 1), got {}", self.quality_rel_tol));
        }
        Ok(())
    }

    /// The chunks of a cell that this shard computes.
    fn chunks(&self) -> Vec<u64> {
        let n = self.samples.div_ceil(CHUNK);
        (0..n).filter(|c| c % self.shard.1 == self.shard.0).collect()
    }

    /// Candidates in chunk `c`.
    fn chunk_len(&self, c: u64) -> u64 {
        CHUNK.min(self.samples - c * CHUNK)
    }
}

/// What a cell measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum CellKind {
    /// Force-closure ratio of k random contacts.
    ForceClosure { k: usize },
    /// Q_BF(OWS) of force-closure 4-contact grasps.
    Quality,
}

impl CellKind {
    /// A file-name tag.
    pub fn tag(&self) -> String {
        match self {
            CellKind::ForceClosure { k } => format!("fc{k}"),
            CellKind::Quality => "quality".into(),
        }
    }

    fn code(&self) -> u64 {
        match self {
            CellKind::ForceClosure { k } => *k as u64,
            CellKind::Quality => 100,
        }
    }
}

/// The counts of one cell (or a part of it): everything adds.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Counts {
    /// Candidates drawn.
    pub drawn: u64,
    /// Force closure, proven.
    pub force_closure: u64,
    /// Budget ran out before force closure was decided.
    pub undecided: u64,
    /// Quality study: Q_BF histogram of the midpoints of the certified bounds.
    pub histogram: Vec<u64>,
    /// Quality study: grasps proven better than the human-like grasp.
    pub better_than_human: u64,
    /// Quality study: grasps whose comparison with the human grasp stayed open.
    pub human_undecided: u64,
    /// Quality study: sum of the bound widths `upper − lower`, in units of 10⁻¹², so
    /// that sums are exact in any order.
    pub width_sum_pico: u64,
    /// Chunks included (sorted), so that merges can check for overlaps and gaps.
    pub chunks: Vec<u64>,
    /// CPU seconds spent (summed over threads).
    pub cpu_seconds: f64,
}

impl Counts {
    fn add(&mut self, o: &Counts) {
        self.drawn += o.drawn;
        self.force_closure += o.force_closure;
        self.undecided += o.undecided;
        if self.histogram.len() < o.histogram.len() {
            self.histogram.resize(o.histogram.len(), 0);
        }
        for (a, b) in self.histogram.iter_mut().zip(&o.histogram) {
            *a += b;
        }
        self.better_than_human += o.better_than_human;
        self.human_undecided += o.human_undecided;
        self.width_sum_pico += o.width_sum_pico;
        self.chunks.extend(&o.chunks);
        self.chunks.sort_unstable();
        self.cpu_seconds += o.cpu_seconds;
    }
}

/// One finished cell, as written to `cells/<object>_<tag>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The object's name.
    pub object: String,
    /// What it measures.
    pub kind: CellKind,
    /// The counts.
    pub counts: Counts,
    /// The human-like grasp's Q_BF(OWS) bounds (quality cells).
    pub human: Option<[f64; 2]>,
    /// The human grasp's type, from its file.
    pub human_type: Option<String>,
    /// Wall seconds for this cell in this run.
    pub wall_seconds: f64,
}

/// An object ready for sampling.
pub struct PreparedObject {
    /// Its name.
    pub name: String,
    mesh: Mesh,
    sampler: SurfaceSampler,
    ellipsoid: OwsEllipsoid,
    human: HumanGrasp,
    human_q: [f64; 2],
}

fn object_seed(seed: u64, name: &str, what: u64, chunk: u64) -> u64 {
    // FNV-1a over the name, then a splitmix of the parts: value-stable across platforms.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    let mut x =
        seed ^ h.rotate_left(17) ^ what.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ chunk.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

impl PreparedObject {
    /// Loads `objects/<name>.obj` and its human grasp, samples the OWS (seeded) and builds
    /// its ellipsoid, and measures the human grasp.
    pub fn load(objects: &Path, name: &str, config: &StudyConfig) -> Result<Self, Error> {
        let err = |message: String| Error::Object { name: name.into(), message };
        let mesh =
            Mesh::load(objects.join(format!("{name}.obj")), Default::default()).map_err(|e| err(e.to_string()))?;
        let sampler = SurfaceSampler::new(&mesh).ok_or_else(|| err("the mesh has no area".into()))?;
        let mut rng = ChaCha8Rng::seed_from_u64(object_seed(config.seed, name, 999, 0));
        let ows_config = OwsConfig { samples: config.ows_samples, ..Default::default() };
        let ows = ObjectWrenchSpace::sample(&mesh, &ows_config, &mut rng).map_err(|e| err(e.to_string()))?;
        let ellipsoid = OwsEllipsoid::new(&ows, None).map_err(|e| err(e.to_string()))?;
        let human = HumanGrasp::load(&objects.join(format!("{name}.human.json")))?;
        let friction = Friction::new(config.mu).map_err(|e| err(e.to_string()))?;
        let tight = QualityConfig { rel_tol: 1e-6, max_iterations: 20_000, ..Default::default() };
        let report = ows_quality(&human.grasp()?, friction, &ellipsoid, &tight).map_err(|e| err(e.to_string()))?;
        let human_q = match report.quality {
            Quality::ForceClosure(b) => [b.lower, b.upper],
            other => return Err(err(format!("the human-like grasp is not force closure: {other:?}"))),
        };
        Ok(Self { name: name.into(), mesh, sampler, ellipsoid, human, human_q })
    }

    /// The human grasp's certified Q_BF(OWS) bounds.
    pub fn human_quality(&self) -> [f64; 2] {
        self.human_q
    }

    fn draw(&self, k: usize, rng: &mut ChaCha8Rng) -> Grasp {
        let contacts = (0..k)
            .map(|_| {
                let s = self.sampler.sample(&self.mesh, rng);
                Contact::new(s.point.coords.into(), s.normal.into_inner().into()).expect("a sampled normal is unit")
            })
            .collect();
        Grasp::new(contacts).expect("k ≥ 2")
    }

    fn run_chunk(&self, kind: CellKind, chunk: u64, config: &StudyConfig) -> Counts {
        let start = std::time::Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(object_seed(config.seed, &self.name, kind.code(), chunk));
        let friction = Friction::new(config.mu).expect("validated");
        let fc_config = QualityConfig { goal: Goal::ForceClosure, ..Default::default() };
        let n = config.chunk_len(chunk);
        let mut counts = Counts { chunks: vec![chunk], ..Default::default() };
        // Force closure is about the origin, whatever the TWS: the sphere measure decides it.
        let sphere = wrench::SphereEvaluator::new(friction, *self.ellipsoid.reference(), wrench::Method::Exact)
            .expect("an exact evaluator")
            .with_config(fc_config);
        let verdict = |g: &Grasp| sphere.try_quality(g).map(|r| r.quality);
        match kind {
            CellKind::ForceClosure { k } => {
                for _ in 0..n {
                    let g = self.draw(k, &mut rng);
                    counts.drawn += 1;
                    match verdict(&g) {
                        Ok(Quality::ForceClosure(_)) => counts.force_closure += 1,
                        Ok(Quality::NotForceClosure(_)) => {}
                        Ok(Quality::Undecided(_)) | Err(_) => counts.undecided += 1,
                    }
                }
            }
            CellKind::Quality => {
                counts.histogram = vec![0; BINS];
                let [h_lo, h_hi] = self.human_q;
                let threshold = 0.5 * (h_lo + h_hi);
                // Each value is refined until its histogram bin and its side of the
                // human grasp's quality are certain, or to the relative tolerance.
                let value = QualityConfig {
                    rel_tol: config.quality_rel_tol,
                    goal: Goal::Histogram { bin_width: Q_MAX / BINS as f64, threshold },
                    ..Default::default()
                };
                let mut got = 0;
                while got < n {
                    let g = self.draw(4, &mut rng);
                    counts.drawn += 1;
                    match verdict(&g) {
                        Ok(Quality::ForceClosure(_)) => {}
                        Ok(Quality::NotForceClosure(_)) => continue,
                        Ok(Quality::Undecided(_)) | Err(_) => {
                            counts.undecided += 1;
                            continue;
                        }
                    }
                    let Ok(report) = ows_quality(&g, friction, &self.ellipsoid, &value) else {
                        counts.undecided += 1;
                        continue;
                    };
                    let b = match report.quality {
                        Quality::ForceClosure(b) => b,
                        Quality::NotForceClosure(_) => continue,
                        Quality::Undecided(_) => {
                            counts.undecided += 1;
                            continue;
                        }
                    };
                    got += 1;
                    counts.force_closure += 1;
                    let mid = 0.5 * (b.lower + b.upper);
                    counts.width_sum_pico += ((b.upper - b.lower) * 1e12).round() as u64;
                    let bin = ((mid / Q_MAX * BINS as f64) as usize).min(BINS - 1);
                    counts.histogram[bin] += 1;
                    // Better than the human grasp: settled on the certified bounds,
                    // refined with a threshold goal when they straddle it.
                    let better = if b.lower > h_hi {
                        Some(true)
                    } else if b.upper <= h_lo {
                        Some(false)
                    } else {
                        let t = QualityConfig { goal: Goal::Threshold(threshold), rel_tol: 1e-9, ..Default::default() };
                        match ows_quality(&g, friction, &self.ellipsoid, &t).map(|r| r.quality) {
                            Ok(Quality::ForceClosure(b)) if b.lower > threshold => Some(true),
                            Ok(Quality::ForceClosure(b)) if b.upper <= threshold => Some(false),
                            _ => None,
                        }
                    };
                    match better {
                        Some(true) => counts.better_than_human += 1,
                        Some(false) => {}
                        None => counts.human_undecided += 1,
                    }
                }
            }
        }
        counts.cpu_seconds = start.elapsed().as_secs_f64();
        counts
    }
}

/// The cells of a study, in order.
pub fn cells(config: &StudyConfig) -> Vec<(String, CellKind)> {
    let mut out = Vec::new();
    for o in &config.objects {
        for &k in &config.contacts {
            out.push((o.clone(), CellKind::ForceClosure { k }));
        }
        out.push((o.clone(), CellKind::Quality));
    }
    out
}

/// Where a cell's file goes in a run directory.
pub fn cell_path(dir: &Path, object: &str, kind: CellKind) -> PathBuf {
    dir.join("cells").join(format!("{object}_{}.json", kind.tag()))
}

/// Options of a run that do not change its result.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Where `objects/<name>.obj` and the human grasps are.
    pub objects_dir: PathBuf,
    /// The run directory (`target/stats/<run>`).
    pub out: PathBuf,
    /// Worker threads (0: rayon's default).
    pub threads: usize,
    /// Skip cells whose file exists (and matches the parameters).
    pub resume: bool,
    /// Show progress bars (on a terminal only).
    pub progress: bool,
}

/// Runs a study: every cell not already done, each written to disk as it finishes, then
/// the summary outputs. Returns the cells.
pub fn run(config: &StudyConfig, options: &RunOptions) -> Result<Vec<Cell>, Error> {
    config.validate()?;
    if options.threads > grasp::MAX_THREADS {
        let message = format!("{} threads; at most {}", options.threads, grasp::MAX_THREADS);
        return Err(Error::Option { option: "--threads", message });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| Error::Option { option: "--threads", message: e.to_string() })?;
    std::fs::create_dir_all(options.out.join("cells")).map_err(io(&options.out))?;
    report::write_json(&options.out.join("config.json"), config)?;
    let mut done = Vec::new();
    let mut prepared: Option<PreparedObject> = None;
    let bars = indicatif::MultiProgress::new();
    if !(options.progress && std::io::IsTerminal::is_terminal(&std::io::stderr())) {
        bars.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    for (object, kind) in cells(config) {
        let path = cell_path(&options.out, &object, kind);
        if options.resume && path.exists() {
            let cell: Cell = report::read_json(&path)?;
            if cell.counts.chunks == config.chunks() {
                done.push(cell);
                continue;
            }
        }
        if prepared.as_ref().is_none_or(|p| p.name != object) {
            prepared = Some(PreparedObject::load(&options.objects_dir, &object, config)?);
        }
        let p = prepared.as_ref().expect("just loaded");
        let chunks = config.chunks();
        let bar = bars.add(indicatif::ProgressBar::new(chunks.iter().map(|&c| config.chunk_len(c)).sum()));
        bar.set_style(
            indicatif::ProgressStyle::with_template("{prefix:>16} [{bar:30}] {pos}/{len} {per_sec} ETA {eta}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_prefix(format!("{object} {}", kind.tag()));
        let start = std::time::Instant::now();
        let parts: Vec<Counts> = pool.install(|| {
            chunks
                .par_iter()
                .map(|&c| {
                    let counts = p.run_chunk(kind, c, config);
                    bar.inc(config.chunk_len(c));
                    counts
                })
                .collect()
        });
        bar.finish();
        let mut counts = Counts::default();
        for part in &parts {
            counts.add(part);
        }
        let human = (kind == CellKind::Quality).then(|| p.human_quality());
        let human_type = (kind == CellKind::Quality).then(|| p.human.grasp_type.clone());
        let cell = Cell { object, kind, counts, human, human_type, wall_seconds: start.elapsed().as_secs_f64() };
        report::write_json(&path, &cell)?;
        done.push(cell);
    }
    write_outputs(&options.out, config, &done)?;
    Ok(done)
}

/// A Wilson 95 % interval for `k` successes in `n` trials.
pub fn wilson(k: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (z, n) = (1.959_963_984_540_054, n as f64);
    let p = k as f64 / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * ((p * (1.0 - p) + z * z / (4.0 * n)) / n).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// Candidates needed for at least one success with probability `confidence` when each
/// succeeds with probability `p`; `None` when p = 0.
pub fn candidates_needed(p: f64, confidence: f64) -> Option<u64> {
    if p <= 0.0 {
        return None;
    }
    if p >= 1.0 {
        return Some(1);
    }
    Some(((1.0 - confidence).ln() / (1.0 - p).ln()).ceil() as u64)
}

#[cfg(test)]
mod tests;
