//! The generate-and-test loop of fig. 6.16: candidates go through the stages in order of
//! cost, in parallel batches whose results are taken in candidate order.

use crate::Error;
use grasp::{
    Bounds, CollisionChecker, ContactGenerator, Grasp, GraspFilter, HandConfiguration, HandConfigurator, Quality,
    QualityEvaluator,
};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The stage names, in pipeline order, as they appear in counters and files.
pub const STAGE_NAMES: [&str; 7] = ["contacts", "constraints", "force_closure", "quality", "edges", "ik", "collision"];

/// Index of each stage in [`STAGE_NAMES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// 1: contact generation.
    Contacts,
    /// 2: gripper constraints.
    Constraints,
    /// 3: heuristic force closure.
    ForceClosure,
    /// 4: quality threshold.
    Quality,
    /// 5: edge check.
    Edges,
    /// 6: fingertip IK.
    Ik,
    /// 7: collision.
    Collision,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 7] = [
        Stage::Contacts,
        Stage::Constraints,
        Stage::ForceClosure,
        Stage::Quality,
        Stage::Edges,
        Stage::Ik,
        Stage::Collision,
    ];

    /// The stage's name.
    pub fn name(self) -> &'static str {
        STAGE_NAMES[self as usize]
    }
}

/// The swappable stages. Each is one of the core crate's small traits.
pub struct Stages {
    /// 1: draws candidate contacts.
    pub generator: Box<dyn ContactGenerator + Send + Sync>,
    /// 2: gripper constraints.
    pub constraints: Box<dyn GraspFilter + Send + Sync>,
    /// 3: the heuristic force-closure test.
    pub force_closure: Box<dyn GraspFilter + Send + Sync>,
    /// 4: the screening quality evaluator (may stop as soon as the threshold is settled).
    pub quality: Box<dyn QualityEvaluator + Send + Sync>,
    /// 4: a candidate passes when its certified lower bound exceeds this.
    pub min_quality: f64,
    /// The evaluator for the reported bounds of accepted grasps (tighter tolerance).
    pub measure: Box<dyn QualityEvaluator + Send + Sync>,
    /// 5: the edge check.
    pub edges: Box<dyn GraspFilter + Send + Sync>,
    /// 6: fingertip IK.
    pub ik: Box<dyn HandConfigurator + Send + Sync>,
    /// 7: collision.
    pub collision: Box<dyn CollisionChecker + Send + Sync>,
}

/// When to stop and how to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanConfig {
    /// Stop after this many accepted grasps.
    pub grasps: usize,
    /// Stop when this much wall time has passed since the start of planning.
    pub time_limit: Duration,
    /// Stop after this many candidates.
    pub max_candidates: u64,
    /// The seed; candidate `i` draws from `mix(seed, i)`.
    pub seed: u64,
    /// Worker threads; 0 means one per core.
    pub threads: usize,
    /// Keep every rejected candidate (its contacts, stage and reason) in the plan.
    pub record_rejections: bool,
}

impl Default for PlanConfig {
    fn default() -> Self {
        Self {
            grasps: 5,
            time_limit: Duration::from_secs(10),
            max_candidates: 1_000_000,
            seed: 1,
            threads: 0,
            record_rejections: false,
        }
    }
}

impl PlanConfig {
    /// Refuses a zero grasp count, a zero time limit, a zero candidate budget or more
    /// than [`grasp::MAX_THREADS`] threads.
    pub fn validate(&self) -> Result<(), Error> {
        if self.grasps == 0 {
            return Err(Error::Option { what: "grasps", value: "0".into(), need: "at least 1" });
        }
        if self.time_limit.is_zero() {
            return Err(Error::Option { what: "time limit", value: "0 s".into(), need: "a positive duration" });
        }
        if self.max_candidates == 0 {
            return Err(Error::Option { what: "max candidates", value: "0".into(), need: "at least 1" });
        }
        if self.threads > grasp::MAX_THREADS {
            return Err(Error::Option { what: "threads", value: self.threads.to_string(), need: "at most 1024" });
        }
        Ok(())
    }
}

/// Counters of one stage.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageStats {
    /// The stage's name.
    pub name: String,
    /// Candidates that reached the stage.
    pub tried: u64,
    /// Candidates that passed it.
    pub passed: u64,
    /// CPU time spent in it, summed over threads, in s.
    pub seconds: f64,
    /// The first few rejection reasons, for diagnosis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub examples: Vec<String>,
}

impl StageStats {
    /// The fraction of the candidates reaching the stage that it rejected.
    pub fn rejection_rate(&self) -> f64 {
        if self.tried == 0 { 0.0 } else { (self.tried - self.passed) as f64 / self.tried as f64 }
    }
}

/// An accepted grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedGrasp {
    /// The candidate's index in the seeded sequence.
    pub candidate: u64,
    /// The contacts, in the object frame.
    pub grasp: Grasp,
    /// The certified bounds of Q from the measuring evaluator.
    pub quality: Bounds,
    /// The hand configuration from IK.
    pub configuration: HandConfiguration,
}

/// A rejected candidate, for study.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejected {
    /// The candidate's index.
    pub candidate: u64,
    /// The stage that rejected it.
    pub stage: Stage,
    /// Why.
    pub reason: String,
    /// Its contacts (none when generation failed).
    pub grasp: Option<Grasp>,
}

/// Why planning stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The requested number of grasps was found.
    Grasps,
    /// The time limit was reached.
    TimeLimit,
    /// The candidate budget was spent.
    Candidates,
}

impl StopReason {
    /// A short name for files.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Grasps => "grasps",
            StopReason::TimeLimit => "time_limit",
            StopReason::Candidates => "candidates",
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Accepted grasps, best lower bound first (ties by candidate index).
    pub grasps: Vec<PlannedGrasp>,
    /// Per-stage counters, in pipeline order, then `measure` for the accepted grasps.
    pub stages: Vec<StageStats>,
    /// Candidates drawn and judged (a prefix of the seeded sequence).
    pub candidates: u64,
    /// Wall time of the run.
    pub elapsed: Duration,
    /// Wall time until the first accepted grasp was known.
    pub time_to_first: Option<Duration>,
    /// Wall time until the `n`-th accepted grasp was known, for each `n`.
    pub time_to_each: Vec<Duration>,
    /// Why the run stopped.
    pub stop: StopReason,
    /// The rejected candidates, when asked for.
    pub rejected: Vec<Rejected>,
}

impl Plan {
    /// When no grasp was found: which stage stopped the candidates, with an example.
    pub fn diagnosis(&self) -> Option<String> {
        if !self.grasps.is_empty() {
            return None;
        }
        let worst = self.stages.iter().take(STAGE_NAMES.len()).filter(|s| s.tried > s.passed).max_by(|a, b| {
            (a.tried - a.passed).cmp(&(b.tried - b.passed)).then(a.rejection_rate().total_cmp(&b.rejection_rate()))
        });
        let last = self.stages.iter().take(STAGE_NAMES.len()).rev().find(|s| s.tried > 0 && s.passed == 0);
        let mut text = format!(
            "no grasp in {} candidates ({:.2} s, stopped on {})",
            self.candidates,
            self.elapsed.as_secs_f64(),
            self.stop.name()
        );
        if let Some(s) = worst {
            text += &format!("; stage {} rejected {} of {}", s.name, s.tried - s.passed, s.tried);
            if let Some(e) = s.examples.first() {
                text += &format!(", e.g. \"{e}\"");
            }
        }
        if let Some(s) = last
            && worst.is_none_or(|w| w.name != s.name)
        {
            text += &format!("; nothing passed stage {}", s.name);
            if let Some(e) = s.examples.first() {
                text += &format!(", e.g. \"{e}\"");
            }
        }
        Some(text)
    }
}

/// Examples of rejection reasons kept per stage.
pub const EXAMPLES: usize = 3;

enum Verdict {
    Skipped,
    Rejected { stage: Stage, reason: String, grasp: Option<Grasp> },
    Accepted(Box<PlannedGrasp>),
}

struct Outcome {
    candidate: u64,
    times: [f64; 8],
    verdict: Verdict,
    finished: Duration,
}

/// A candidate's seed from the run's seed and its index: SplitMix64's output function
/// of `seed ^ (index + 1)·γ`, γ its golden-ratio increment. For seed 0 this is the
/// SplitMix64 stream started at 0.
pub fn candidate_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The planner: stages and a run loop.
pub struct Planner {
    stages: Stages,
}

impl Planner {
    /// A planner over these stages.
    pub fn new(stages: Stages) -> Self {
        Self { stages }
    }

    /// The stages.
    pub fn stages(&self) -> &Stages {
        &self.stages
    }

    /// Runs one candidate through the stages.
    fn candidate(&self, index: u64, seed: u64, deadline: Instant, start: Instant) -> Outcome {
        let mut times = [0.0; 8];
        let mut clock = Instant::now();
        if clock >= deadline {
            return Outcome { candidate: index, times, verdict: Verdict::Skipped, finished: clock - start };
        }
        let mut lap = |stage: usize, clock: &mut Instant| {
            let now = Instant::now();
            times[stage] += (now - *clock).as_secs_f64();
            *clock = now;
        };
        let s = &self.stages;
        let reject = |stage: Stage, reason: String, grasp: Option<Grasp>| Verdict::Rejected { stage, reason, grasp };
        let verdict = 'run: {
            let (grasp, hint) = match s.generator.generate(candidate_seed(seed, index)) {
                Ok(c) => (c.grasp, c.hint),
                Err(reason) => break 'run reject(Stage::Contacts, reason, None),
            };
            lap(0, &mut clock);
            if let Err(reason) = s.constraints.test(&grasp) {
                break 'run reject(Stage::Constraints, reason, Some(grasp));
            }
            lap(1, &mut clock);
            if let Err(reason) = s.force_closure.test(&grasp) {
                break 'run reject(Stage::ForceClosure, reason, Some(grasp));
            }
            lap(2, &mut clock);
            let screened = s.quality.quality(&grasp).quality;
            if let Err(reason) = passes(&screened, s.min_quality) {
                break 'run reject(Stage::Quality, reason, Some(grasp));
            }
            lap(3, &mut clock);
            if let Err(reason) = s.edges.test(&grasp) {
                break 'run reject(Stage::Edges, reason, Some(grasp));
            }
            lap(4, &mut clock);
            let solved = match &hint {
                Some(h) => s.ik.configure_near(&grasp, h),
                None => s.ik.configure(&grasp),
            };
            let configuration = match solved {
                Ok(c) => c,
                Err(r) => break 'run reject(Stage::Ik, r.to_string(), Some(grasp)),
            };
            lap(5, &mut clock);
            if let Err(c) = s.collision.check(&grasp, &configuration) {
                break 'run reject(Stage::Collision, c.to_string(), Some(grasp));
            }
            lap(6, &mut clock);
            let quality = s.measure.quality(&grasp).quality;
            let bounds = match quality {
                Quality::ForceClosure(b) => b,
                // The screening proved the bound; a failed re-measurement keeps it.
                _ => screened.bounds(),
            };
            lap(7, &mut clock);
            Verdict::Accepted(Box::new(PlannedGrasp { candidate: index, grasp, quality: bounds, configuration }))
        };
        if let Verdict::Rejected { stage, .. } = &verdict {
            lap(*stage as usize, &mut clock);
        }
        Outcome { candidate: index, times, verdict, finished: clock - start }
    }

    /// Plans: `threads` workers each take the next candidate as soon as they are free, and
    /// the results are read in candidate order, so that the grasps found are a prefix of
    /// the same seeded sequence whatever the thread count.
    ///
    /// When the time limit falls, the candidates after the first one skipped are dropped,
    /// so that the result stays such a prefix.
    pub fn plan(&self, config: &PlanConfig) -> Result<Plan, Error> {
        config.validate()?;
        let threads = if config.threads == 0 {
            std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
        } else {
            config.threads
        };
        let start = Instant::now();
        let deadline = start + config.time_limit;
        let mut stages: Vec<StageStats> = STAGE_NAMES
            .iter()
            .chain(std::iter::once(&"measure"))
            .map(|n| StageStats { name: n.to_string(), tried: 0, passed: 0, seconds: 0.0, examples: Vec::new() })
            .collect();
        let mut grasps = Vec::new();
        let mut rejected = Vec::new();
        let mut time_to_each: Vec<Duration> = Vec::new();
        let mut known = Duration::ZERO;
        let mut next = 0u64;
        // Workers take the next candidate index as soon as they are free and send the
        // outcome back; this thread reads the outcomes in candidate order, so that what it
        // keeps is a prefix of the seeded sequence whatever the thread count or timing.
        let taken = AtomicU64::new(0);
        let done = AtomicBool::new(false);
        let (tx, rx) = std::sync::mpsc::channel::<Outcome>();
        let stop = std::thread::scope(|scope| -> Result<StopReason, Error> {
            for _ in 0..threads {
                let tx = tx.clone();
                let (taken, done) = (&taken, &done);
                let spawned = std::thread::Builder::new().spawn_scoped(scope, move || {
                    while !done.load(Ordering::Relaxed) {
                        let i = taken.fetch_add(1, Ordering::Relaxed);
                        if i >= config.max_candidates {
                            break;
                        }
                        // A stage that panics stops the others at once, so that the panic
                        // reaches the caller when the scope joins instead of at the deadline.
                        let o = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                            self.candidate(i, config.seed, deadline, start)
                        })) {
                            Ok(o) => o,
                            Err(panic) => {
                                done.store(true, Ordering::Relaxed);
                                std::panic::resume_unwind(panic)
                            }
                        };
                        let skipped = matches!(o.verdict, Verdict::Skipped);
                        if tx.send(o).is_err() || skipped {
                            break;
                        }
                    }
                });
                if let Err(e) = spawned {
                    done.store(true, Ordering::Relaxed);
                    return Err(Error::Threads { message: e.to_string() });
                }
            }
            drop(tx);
            let mut waiting: std::collections::BTreeMap<u64, Outcome> = std::collections::BTreeMap::new();
            let stop = 'outer: loop {
                while let Some(o) = waiting.remove(&next) {
                    if matches!(o.verdict, Verdict::Skipped) {
                        break 'outer StopReason::TimeLimit;
                    }
                    next = o.candidate + 1;
                    known = known.max(o.finished);
                    for (k, t) in o.times.iter().enumerate() {
                        stages[k].seconds += t;
                    }
                    match o.verdict {
                        Verdict::Skipped => unreachable!("handled above"),
                        Verdict::Rejected { stage, reason, grasp } => {
                            for s in &mut stages[..stage as usize] {
                                s.tried += 1;
                                s.passed += 1;
                            }
                            let s = &mut stages[stage as usize];
                            s.tried += 1;
                            if s.examples.len() < EXAMPLES && !s.examples.contains(&reason) {
                                s.examples.push(reason.clone());
                            }
                            if config.record_rejections {
                                rejected.push(Rejected { candidate: o.candidate, stage, reason, grasp });
                            }
                        }
                        Verdict::Accepted(g) => {
                            for s in &mut stages {
                                s.tried += 1;
                                s.passed += 1;
                            }
                            grasps.push(*g);
                            time_to_each.push(known);
                            if grasps.len() >= config.grasps {
                                break 'outer StopReason::Grasps;
                            }
                        }
                    }
                }
                if next >= config.max_candidates {
                    break StopReason::Candidates;
                }
                match rx.recv() {
                    Ok(o) => {
                        waiting.insert(o.candidate, o);
                    }
                    // Every worker has stopped without the next candidate: past the deadline
                    // (a worker's skipped candidate ends the prefix above), or after a worker
                    // panicked, which the scope's join then passes on.
                    Err(_) => break StopReason::TimeLimit,
                }
            };
            done.store(true, Ordering::Relaxed);
            Ok(stop)
        })?;
        grasps.sort_by(|a, b| b.quality.lower.total_cmp(&a.quality.lower).then(a.candidate.cmp(&b.candidate)));
        Ok(Plan {
            grasps,
            stages,
            candidates: next,
            elapsed: start.elapsed(),
            time_to_first: time_to_each.first().copied(),
            time_to_each,
            stop,
            rejected,
        })
    }
}

/// Stage 4's rule: certified force closure with a lower bound above the threshold.
pub(crate) fn passes(q: &Quality, min_quality: f64) -> Result<(), String> {
    match q {
        Quality::ForceClosure(b) if b.lower > min_quality => Ok(()),
        Quality::ForceClosure(b) if b.upper <= min_quality => {
            Err(format!("Q ≤ {:.4} below the threshold {min_quality:.4}", b.upper))
        }
        Quality::ForceClosure(b) => {
            Err(format!("Q in [{:.4}, {:.4}] not certified above the threshold {min_quality:.4}", b.lower, b.upper))
        }
        Quality::NotForceClosure(_) => Err("not force closure (exact test)".into()),
        Quality::Undecided(b) => Err(format!("force closure undecided, Q in [{:.4}, {:.4}]", b.lower, b.upper)),
    }
}
