//! The library behind the `grasp` command: reading grasp files and evaluating them
//! (chapter §6.3). The binary only parses arguments and prints.
//!
//! ```
//! let input = r#"{"mu":0.5,"torque_length":0.05,
//!   "grasps":[{"contacts":[
//!     {"point":[0.05,0,0],"normal":[1,0,0]},{"point":[-0.05,0,0],"normal":[-1,0,0]},
//!     {"point":[0,0.05,0],"normal":[0,1,0]},{"point":[0,-0.05,0],"normal":[0,-1,0]},
//!     {"point":[0,0,0.05],"normal":[0,0,1]}]}]}"#;
//! let file = cli::QualityInput::parse(input)?;
//! let lines = cli::evaluate(&file, &cli::QualityOptions::default())?;
//! assert!(lines[0].force_closure);
//! # Ok::<(), cli::Error>(())
//! ```

use grasp::{Contact, Friction, Grasp, Quality, TorqueReference, Wrench};
use serde::{Deserialize, Serialize};
use std::time::Instant;
use wrench::{EdgeConvention, GraspWrenchSpace, Method, QualityConfig, SphereEvaluator};

/// The errors of the command line, each naming the bad value and where it is.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file is not valid JSON of the expected shape.
    #[error("cannot parse the grasp file: {0}")]
    Json(#[from] serde_json::Error),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// A value in grasp `grasp` was invalid.
    #[error("grasp {grasp}, {field}: {source}")]
    Value { grasp: usize, field: String, source: grasp::Error },
    /// No friction coefficient for a grasp.
    #[error("grasp {grasp}: no \"mu\" given, neither in the grasp nor at the top level")]
    MissingMu { grasp: usize },
    /// A task TWS was asked for but the file has no task wrenches.
    #[error("--tws wrenches needs \"task_wrenches\" in the file")]
    MissingTasks,
    /// The file has no grasps.
    #[error("the file has no grasps")]
    NoGrasps,
    /// The evaluation failed.
    #[error("grasp {grasp}: {source}")]
    Wrench { grasp: usize, source: wrench::Error },
}

/// One contact as written in files: a point in m and the outward surface normal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSpec {
    /// The contact point in the object frame, in m.
    pub point: [f64; 3],
    /// The outward unit surface normal (any positive length is normalised).
    pub normal: [f64; 3],
    /// The finger that makes the contact, where a planner assigned one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finger: Option<String>,
}

/// One grasp as written in files, with optional per-grasp parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspSpec {
    /// The contacts.
    pub contacts: Vec<ContactSpec>,
    /// Friction coefficient for this grasp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Torque length λ for this grasp, in m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_length: Option<f64>,
    /// Reference point r for this grasp, in m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<[f64; 3]>,
}

/// The input of `grasp quality`. Unknown fields are ignored, so a planner's output
/// file can be read back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QualityInput {
    /// Friction coefficient for every grasp that does not set its own.
    #[serde(default)]
    pub mu: Option<f64>,
    /// Torque length λ in m; 1 m when absent.
    #[serde(default)]
    pub torque_length: Option<f64>,
    /// Reference point r in m; the origin when absent.
    #[serde(default)]
    pub reference: Option<[f64; 3]>,
    /// The grasps.
    pub grasps: Vec<GraspSpec>,
    /// Task wrenches `[fx, fy, fz, tx, ty, tz]` in N and N·m for `--tws wrenches`.
    #[serde(default)]
    pub task_wrenches: Option<Vec<[f64; 6]>>,
}

impl QualityInput {
    /// Parses a grasp file.
    pub fn parse(text: &str) -> Result<Self, Error> {
        Ok(serde_json::from_str(text)?)
    }

    /// Reads and parses a grasp file.
    pub fn read(path: &str) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_string(), source })?;
        Self::parse(&text)
    }
}

/// A grasp ready for evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The contacts.
    pub grasp: Grasp,
    /// The friction coefficient.
    pub friction: Friction,
    /// Torque reference and length.
    pub reference: TorqueReference,
}

/// Validates grasp `index` of `input`, naming the bad field on error.
pub fn prepare(input: &QualityInput, index: usize) -> Result<Prepared, Error> {
    let spec = &input.grasps[index];
    let value = |field: String| move |source| Error::Value { grasp: index, field, source };
    let mu = spec.mu.or(input.mu).ok_or(Error::MissingMu { grasp: index })?;
    let friction = Friction::new(mu).map_err(value("mu".into()))?;
    let length = spec.torque_length.or(input.torque_length).unwrap_or(1.0);
    let origin = spec.reference.or(input.reference).unwrap_or([0.0; 3]);
    let reference = TorqueReference::new(origin, length).map_err(value("reference/torque_length".into()))?;
    let contacts = spec
        .contacts
        .iter()
        .enumerate()
        .map(|(i, c)| Contact::new(c.point, c.normal).map_err(value(format!("contact {i}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let grasp = Grasp::new(contacts).map_err(value("contacts".into()))?;
    Ok(Prepared { grasp, friction, reference })
}

/// Which task wrench space to measure against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tws {
    /// The unit ball: Q is the radius of the largest ball about the origin in the GWS.
    #[default]
    Sphere,
    /// The file's task wrenches: Q is the largest common scale that fits them all.
    Wrenches,
}

/// How to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityOptions {
    /// The GWS model.
    pub method: Method,
    /// The task wrench space.
    pub tws: Tws,
    /// Tolerances.
    pub config: QualityConfig,
}

impl Default for QualityOptions {
    fn default() -> Self {
        Self { method: Method::Exact, tws: Tws::Sphere, config: QualityConfig::default() }
    }
}

/// One output line of `grasp quality`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QualityLine {
    /// The grasp's index in the file.
    pub index: usize,
    /// True when force closure was proved (sphere TWS), or when every task wrench can be
    /// resisted at a positive scale (task TWS).
    pub force_closure: bool,
    /// `force_closure`, `not_force_closure` or `undecided`.
    pub verdict: String,
    /// Certified lower bound on Q (N for the sphere; dimensionless for task wrenches).
    pub lower: f64,
    /// Certified upper bound on Q.
    pub upper: f64,
    /// Refinement steps.
    pub iterations: usize,
    /// Vertices of the final hull.
    pub vertices: usize,
    /// Facets of the final hull.
    pub facets: usize,
    /// For a task TWS: the index of the weakest task wrench.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_task: Option<usize>,
    /// Wall time of the evaluation, in µs.
    pub micros: f64,
}

/// Evaluates every grasp of `input`.
pub fn evaluate(input: &QualityInput, options: &QualityOptions) -> Result<Vec<QualityLine>, Error> {
    if input.grasps.is_empty() {
        return Err(Error::NoGrasps);
    }
    let tasks: Option<Vec<Wrench>> = match options.tws {
        Tws::Sphere => None,
        Tws::Wrenches => Some(
            input
                .task_wrenches
                .as_ref()
                .ok_or(Error::MissingTasks)?
                .iter()
                .map(|t| Wrench::from_column_slice(t))
                .collect(),
        ),
    };
    (0..input.grasps.len()).map(|i| evaluate_one(input, i, options, tasks.as_deref())).collect()
}

fn evaluate_one(
    input: &QualityInput,
    index: usize,
    options: &QualityOptions,
    tasks: Option<&[Wrench]>,
) -> Result<QualityLine, Error> {
    let p = prepare(input, index)?;
    let wrench_err = |source| Error::Wrench { grasp: index, source };
    let start = Instant::now();
    let line = match tasks {
        None => {
            let eval = SphereEvaluator::new(p.friction, p.reference, options.method)
                .map_err(wrench_err)?
                .with_config(options.config);
            let r = eval.try_quality(&p.grasp).map_err(wrench_err)?;
            let b = r.quality.bounds();
            let verdict = match r.quality {
                Quality::ForceClosure(_) => "force_closure",
                Quality::NotForceClosure(_) => "not_force_closure",
                Quality::Undecided(_) => "undecided",
            };
            QualityLine {
                index,
                force_closure: r.quality.is_force_closure(),
                verdict: verdict.into(),
                lower: b.lower,
                upper: b.upper,
                iterations: r.iterations,
                vertices: r.n_vertices,
                facets: r.n_facets,
                worst_task: None,
                micros: 0.0,
            }
        }
        Some(tasks) => {
            // Task wrenches are given in N and N·m: scale torques by 1/λ like the GWS.
            let lambda = p.reference.length();
            let scaled: Vec<Wrench> = tasks
                .iter()
                .map(|t| Wrench::new(t[0], t[1], t[2], t[3] / lambda, t[4] / lambda, t[5] / lambda))
                .collect();
            let gws = GraspWrenchSpace::new(&p.grasp, p.friction, &p.reference);
            let tq = match options.method {
                Method::Exact => wrench::task_quality(
                    &gws,
                    gws.edge_wrenches(wrench::INITIAL_EDGES, EdgeConvention::UnitNorm),
                    &scaled,
                    &options.config,
                ),
                Method::Linf { edges, convention } => {
                    let lin = wrench::LinearizedGws::new(&gws, edges, convention).map_err(wrench_err)?;
                    wrench::task_quality(&lin, gws.edge_wrenches(edges, convention), &scaled, &polytope(options.config))
                }
                Method::L1 { edges, convention } => {
                    let union = wrench::UnionGws::new(&gws, edges, convention).map_err(wrench_err)?;
                    wrench::task_quality(
                        &union,
                        gws.edge_wrenches(edges, convention),
                        &scaled,
                        &polytope(options.config),
                    )
                }
            }
            .map_err(wrench_err)?;
            let resists = tq.bounds.lower > 0.0;
            let verdict = if resists {
                "force_closure"
            } else if tq.bounds.upper <= 0.0 {
                "not_force_closure"
            } else {
                "undecided"
            };
            QualityLine {
                index,
                force_closure: resists,
                verdict: verdict.into(),
                lower: tq.bounds.lower,
                upper: tq.bounds.upper,
                iterations: tq.iterations,
                vertices: tq.n_vertices,
                facets: tq.n_facets,
                worst_task: Some(tq.worst),
                micros: 0.0,
            }
        }
    };
    Ok(QualityLine { micros: start.elapsed().as_secs_f64() * 1e6, ..line })
}

/// A polytope has finitely many vertices: refine to the hull's own tolerance.
fn polytope(config: QualityConfig) -> QualityConfig {
    QualityConfig { rel_tol: 1e-12, abs_tol: 1e-12, ..config }
}

/// Parses a method name and edge count as the command line gives them.
pub fn method(name: &str, edges: usize, convention: EdgeConvention) -> Option<Method> {
    match name {
        "exact" => Some(Method::Exact),
        "l1" => Some(Method::L1 { edges, convention }),
        "linf" => Some(Method::Linf { edges, convention }),
        _ => None,
    }
}
