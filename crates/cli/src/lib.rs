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
    /// The evaluation against the object's wrench space failed (e.g. a grasp out of
    /// scale with the object's torque length).
    #[error("grasp {grasp}: {source}")]
    OwsGrasp { grasp: usize, source: ows_ellipsoid::Error },
    /// The object could not be loaded.
    #[error(transparent)]
    Object(#[from] object::Error),
    /// The object wrench space could not be built.
    #[error("object wrench space: {0}")]
    Ows(#[from] ows_ellipsoid::Error),
    /// An OWS TWS needs an object.
    #[error("--tws {tws} needs --object")]
    NeedsObject { tws: &'static str },
    /// The relative tolerance must lie in (0, 1): at 1 or above, any bounds would do.
    #[error("--rel-tol must lie in (0, 1), got {value}")]
    RelTol { value: f64 },
    /// A linearised GWS was asked for with a TWS that measures the exact one.
    #[error("--method {method} applies to --tws sphere and wrenches; --tws {tws} measures the exact GWS")]
    MethodNeedsSphere { method: &'static str, tws: &'static str },
    /// Standard output refused a write (other than a reader closing the pipe, which
    /// `grasp` takes as having all it wanted).
    #[error("cannot write to standard output: {0}")]
    Output(std::io::Error),
}

/// One contact as written in files (shared with the planner's output).
pub use planner::ContactSpec;

/// One grasp as written in files, with optional per-grasp parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspSpec {
    /// The contacts.
    pub contacts: Vec<ContactSpec>,
    /// Friction coefficient for this grasp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Torsional friction length γ of soft fingers for this grasp, in m (a moment about
    /// the normal of at most γ·f_n; 0 is a point contact).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsion: Option<f64>,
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
    /// Torsional friction length γ in m for every grasp that does not set its own: soft
    /// fingers ([`grasp::Friction::soft`]); point contacts (0) when absent.
    #[serde(default)]
    pub torsion: Option<f64>,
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
    let torsion = spec.torsion.or(input.torsion).unwrap_or(0.0);
    let friction = Friction::soft(friction.mu(), torsion).map_err(value("torsion".into()))?;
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
    /// The object's OWS, through its enclosing ellipsoid (§6.4).
    Ows,
    /// The object's OWS and its mass wrench space (gravity), through the ellipsoid.
    OwsGravity,
    /// The object's sampled OWS, exactly (the reference for `Ows`; slower).
    OwsExact,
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
    /// Worker threads; 0 means one per core. The lines come in the file's order
    /// whatever the count, and each line's `micros` is its grasp's time on its thread.
    pub threads: usize,
}

impl Default for QualityOptions {
    fn default() -> Self {
        Self { method: Method::Exact, tws: Tws::Sphere, config: QualityConfig::default(), threads: 0 }
    }
}

/// Grasps evaluated between two hand-overs of a streamed run: results wait for at most
/// this many, and a block's workers are joined before the next block starts.
pub const STREAM_BLOCK: usize = 1024;

/// `f(0), …, f(n − 1)` on `threads` scoped workers (0: one per core) that take the
/// next index as they finish, handed to `sink` in index order, a block of
/// [`STREAM_BLOCK`] indices at a time. It stops at the first error by index, as one
/// at a time would: the results before it have gone to `sink`, and no index after it
/// is started once it has failed. An error from `sink` stops the run too.
fn for_each_index<T: Send>(
    n: usize,
    threads: usize,
    f: impl Fn(usize) -> Result<T, Error> + Sync,
    sink: &mut dyn FnMut(T) -> Result<(), Error>,
) -> Result<(), Error> {
    let threads = match threads {
        0 => std::thread::available_parallelism().map_or(1, |t| t.get()),
        t => t,
    };
    let mut start = 0;
    while start < n {
        let len = STREAM_BLOCK.min(n - start);
        for r in map_block(len, threads.min(len), |j| f(start + j)) {
            sink(r?)?;
        }
        start += len;
    }
    Ok(())
}

/// `f(0), …, f(n − 1)` on `threads` scoped workers, in index order; past the first
/// error it may hold only some of the later ones. Once an index has failed, no later
/// one is started: indices are handed out in order, so every earlier one has been, and
/// finishes.
fn map_block<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> Result<T, Error> + Sync) -> Vec<Result<T, Error>> {
    let mut done: Vec<(usize, Result<T, Error>)> = if threads <= 1 {
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let r = f(i);
            let failed = r.is_err();
            out.push((i, r));
            if failed {
                break;
            }
        }
        out
    } else {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let next = AtomicUsize::new(0);
        // The smallest index that failed so far.
        let failed = AtomicUsize::new(usize::MAX);
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|_| {
                    scope.spawn(|| {
                        let mut out = Vec::new();
                        loop {
                            let i = next.fetch_add(1, Ordering::Relaxed);
                            if i >= n || i > failed.load(Ordering::Relaxed) {
                                return out;
                            }
                            let r = f(i);
                            if r.is_err() {
                                failed.fetch_min(i, Ordering::Relaxed);
                            }
                            out.push((i, r));
                        }
                    })
                })
                .collect();
            // A worker that panicked takes its panic to this thread: a bug, not a bad file.
            workers.into_iter().flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
        })
    };
    done.sort_unstable_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// An object and its wrench spaces, built once per run.
#[derive(Debug, Clone)]
pub struct ObjectContext {
    /// The mesh, oriented outward.
    pub mesh: object::Mesh,
    /// Its validation report.
    pub report: object::MeshReport,
    /// Its mass properties.
    pub mass: object::MassProperties,
    /// The sampled OWS (with the MWS when gravity is asked for).
    pub ows: ows_ellipsoid::ObjectWrenchSpace,
    /// The enclosing ellipsoid of the sampled space.
    pub ellipsoid: ows_ellipsoid::OwsEllipsoid,
    /// Sharp edges at the default angle.
    pub sharp_edges: object::SharpEdges,
}

/// How to build an [`ObjectContext`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectOptions {
    /// Coordinate scale of the file (0.001 for mm).
    pub scale: f64,
    /// OWS surface samples.
    pub samples: usize,
    /// Seed of the OWS samples.
    pub seed: u64,
    /// Reference point r; the centre of mass when `None`.
    pub reference: Option<[f64; 3]>,
    /// Add gravity: `(density in kg/m³, weighting c in 1/N)`.
    pub gravity: Option<(f64, f64)>,
}

impl Default for ObjectOptions {
    fn default() -> Self {
        Self { scale: 1.0, samples: 5000, seed: 1, reference: None, gravity: None }
    }
}

impl ObjectContext {
    /// Loads, orients and samples an object.
    pub fn load(path: &str, options: &ObjectOptions) -> Result<Self, Error> {
        use rand::SeedableRng;
        let mut mesh = object::Mesh::load(path, object::LoadOptions { scale: options.scale })?;
        mesh.orient();
        let report = mesh.report();
        let mass = mesh.mass_properties();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(options.seed);
        let cfg =
            ows_ellipsoid::OwsConfig { samples: options.samples, reference: options.reference, torque_length: None };
        let mut ows = ows_ellipsoid::ObjectWrenchSpace::sample(&mesh, &cfg, &mut rng)?;
        if let Some((density, c)) = options.gravity {
            let mws = ows_ellipsoid::MassWrenchSpace::of_solid(&mesh, density, c)?;
            ows = ows.with_mass(&mws, 256);
        }
        let ellipsoid = ows_ellipsoid::OwsEllipsoid::new(&ows, None)?;
        let sharp_edges = object::SharpEdges::new(&mesh, object::DEFAULT_SHARP_ANGLE);
        Ok(Self { mesh, report, mass, ows, ellipsoid, sharp_edges })
    }
}

/// What `grasp object info` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectInfo {
    /// The file.
    pub file: String,
    /// Vertex count after welding.
    pub vertices: usize,
    /// Triangle count.
    pub triangles: usize,
    /// Closed and manifold.
    pub watertight: bool,
    /// Edges with one triangle.
    pub boundary_edges: usize,
    /// Edges with more than two triangles.
    pub non_manifold_edges: usize,
    /// Degenerate triangles.
    pub degenerate_triangles: usize,
    /// Connected components.
    pub components: usize,
    /// Surface area, m².
    pub area: f64,
    /// Volume, m³, for a closed solid.
    pub volume: Option<f64>,
    /// Centre of mass (uniform density), m; the surface centroid for an open mesh.
    pub center_of_mass: [f64; 3],
    /// `solid` or `surface_fallback`.
    pub mass_method: String,
    /// Bounding box minimum, m.
    pub bbox_min: [f64; 3],
    /// Bounding box maximum, m.
    pub bbox_max: [f64; 3],
    /// OWS torque ellipsoid semi-axes, longest first, in N·m (torque per unit force).
    pub ows_torque_semi_axes: [f64; 3],
    /// Their unit directions.
    pub ows_torque_axes: [[f64; 3]; 3],
    /// Total length of the sharp edges (dihedral angle over 30°, and open rims), m.
    pub sharp_edge_length: f64,
}

impl ObjectInfo {
    /// Collects the facts of a loaded object.
    pub fn new(file: &str, ctx: &ObjectContext) -> Self {
        let r = &ctx.report;
        let (lo, hi) = ctx.mesh.bounding_box();
        let c = ctx.mass.center_of_mass;
        let lambda = ctx.ows.reference().length();
        let axes = ctx.ellipsoid.torque_ellipsoid().axes();
        Self {
            file: file.to_string(),
            vertices: r.n_vertices,
            triangles: r.n_triangles,
            watertight: r.is_watertight(),
            boundary_edges: r.boundary_edges,
            non_manifold_edges: r.non_manifold_edges,
            degenerate_triangles: r.degenerate_triangles,
            components: r.components,
            area: ctx.mass.area,
            volume: ctx.mass.volume,
            center_of_mass: [c.x, c.y, c.z],
            mass_method: match ctx.mass.method {
                object::MassMethod::Solid => "solid",
                object::MassMethod::SurfaceFallback => "surface_fallback",
            }
            .into(),
            bbox_min: [lo.x, lo.y, lo.z],
            bbox_max: [hi.x, hi.y, hi.z],
            ows_torque_semi_axes: axes.map(|a| a.0 * lambda),
            ows_torque_axes: axes.map(|a| [a.1.x, a.1.y, a.1.z]),
            sharp_edge_length: ctx.sharp_edges.length(),
        }
    }

    /// A human-readable summary.
    pub fn text(&self) -> String {
        let v = |a: [f64; 3]| format!("[{:.4}, {:.4}, {:.4}]", a[0], a[1], a[2]);
        let mut s = String::new();
        s += &format!("file                 {}\n", self.file);
        s += &format!("vertices, triangles  {}, {}\n", self.vertices, self.triangles);
        s += &format!(
            "watertight           {} (boundary edges {}, non-manifold edges {}, degenerate triangles {}, components {})\n",
            self.watertight, self.boundary_edges, self.non_manifold_edges, self.degenerate_triangles, self.components
        );
        s += &format!("area                 {:.6e} m²\n", self.area);
        match self.volume {
            Some(vol) => s += &format!("volume               {vol:.6e} m³\n"),
            None => s += "volume               none: the mesh is not a closed solid\n",
        }
        s += &format!("centre of mass       {} m ({})\n", v(self.center_of_mass), self.mass_method);
        s += &format!("bounding box         {} .. {} m\n", v(self.bbox_min), v(self.bbox_max));
        s += &format!(
            "OWS torque ellipsoid semi-axes {:.4e}, {:.4e}, {:.4e} N·m per N along {}, {}, {}\n",
            self.ows_torque_semi_axes[0],
            self.ows_torque_semi_axes[1],
            self.ows_torque_semi_axes[2],
            v(self.ows_torque_axes[0]),
            v(self.ows_torque_axes[1]),
            v(self.ows_torque_axes[2])
        );
        s += &format!("sharp edge length    {:.4} m\n", self.sharp_edge_length);
        s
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
    pub verdict: Verdict,
    /// Certified lower bound on Q (N for the sphere; dimensionless for task wrenches).
    pub lower: f64,
    /// Certified upper bound on Q.
    pub upper: f64,
    /// Whether the bounds meet the tolerance asked for, `upper − lower ≤ max(abs_tol,
    /// rel_tol · upper)`: true for a proof of no force closure (Q = 0), false when
    /// undecided, and false for force closure when the hull stopped first (its support
    /// point within the hull's tolerance, or the iteration budget spent).
    #[serde(default)]
    pub converged: bool,
    /// Refinement steps.
    pub iterations: usize,
    /// Vertices of the final hull.
    pub vertices: usize,
    /// Facets of the final hull.
    pub facets: usize,
    /// For a task TWS: the index of the weakest task wrench (for `not_force_closure`,
    /// the one the witness proves unresisted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_task: Option<usize>,
    /// For `not_force_closure`: the proof, a unit direction `u = (u_f, u_τ)` in the
    /// space of `(f, τ/λ)` along which no wrench of the grasp reaches beyond 10⁻¹² N
    /// plus its rounding allowance; torques are about the measure's reference point and
    /// over its torque length λ (the file's for the sphere TWS and task wrenches, the
    /// object's for the OWS). The grasp cannot resist the disturbance of force `−u_f`
    /// and torque `−λ u_τ`. For the sphere and OWS ellipsoid measures that bound is
    /// `upper`; for task wrenches, `u` has `u·t > 0` for the task wrench `worst_task`
    /// (its torque over λ), which is therefore resisted only at a scale of at most
    /// `upper`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub witness: Option<[f64; 6]>,
    /// Wall time of the evaluation, in µs.
    pub micros: f64,
}

/// What a `grasp quality` line proves about its grasp, written in snake case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Force closure is proved (`lower > 0`); for task wrenches, every one of them can
    /// be resisted at a positive scale.
    ForceClosure,
    /// Not force closure, proved by a direction the grasp cannot push along (for task
    /// wrenches, one along which a task wrench has a positive component).
    NotForceClosure,
    /// Neither could be proved within the iteration budget.
    Undecided,
}

impl Verdict {
    /// The name written in a line, e.g. `not_force_closure`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::ForceClosure => "force_closure",
            Verdict::NotForceClosure => "not_force_closure",
            Verdict::Undecided => "undecided",
        }
    }
}

/// Evaluates every grasp of `input`.
pub fn evaluate(input: &QualityInput, options: &QualityOptions) -> Result<Vec<QualityLine>, Error> {
    evaluate_with_object(input, options, None)
}

/// Evaluates every grasp of `input`, against an object's wrench space where the TWS asks
/// for one. Contacts are in the object's frame.
pub fn evaluate_with_object(
    input: &QualityInput,
    options: &QualityOptions,
    object: Option<&ObjectContext>,
) -> Result<Vec<QualityLine>, Error> {
    let mut lines = Vec::with_capacity(input.grasps.len());
    evaluate_each(input, options, object, &mut |line| {
        lines.push(line);
        Ok(())
    })?;
    Ok(lines)
}

/// Evaluates every grasp of `input` as [`evaluate_with_object`] does, handing the lines
/// to `sink` in the file's order a block of [`STREAM_BLOCK`] grasps at a time: memory
/// stays bounded by a block's lines, whatever the file's length. On the first bad grasp
/// the lines before it have gone to `sink`, and the error names it; an error from
/// `sink` (e.g. [`Error::Output`]) stops the run.
pub fn evaluate_each(
    input: &QualityInput,
    options: &QualityOptions,
    object: Option<&ObjectContext>,
    sink: &mut dyn FnMut(QualityLine) -> Result<(), Error>,
) -> Result<(), Error> {
    if input.grasps.is_empty() {
        return Err(Error::NoGrasps);
    }
    let rel_tol = options.config.rel_tol;
    if !(rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(Error::RelTol { value: rel_tol });
    }
    // With an object, torques are about its centre of mass unless the file says otherwise.
    let defaulted;
    let input = match object {
        Some(o) if input.reference.is_none() => {
            let c = o.mass.center_of_mass;
            defaulted = QualityInput { reference: Some([c.x, c.y, c.z]), ..input.clone() };
            &defaulted
        }
        _ => input,
    };
    let name = match options.tws {
        Tws::Sphere => {
            return for_each_index(
                input.grasps.len(),
                options.threads,
                |i| evaluate_one(input, i, options, None),
                sink,
            );
        }
        Tws::Wrenches => {
            let tasks: Vec<Wrench> = input
                .task_wrenches
                .as_ref()
                .ok_or(Error::MissingTasks)?
                .iter()
                .map(|t| Wrench::from_column_slice(t))
                .collect();
            return for_each_index(
                input.grasps.len(),
                options.threads,
                |i| evaluate_one(input, i, options, Some(&tasks)),
                sink,
            );
        }
        Tws::Ows => "ows",
        Tws::OwsGravity => "ows+gravity",
        Tws::OwsExact => "ows-exact",
    };
    let method = match options.method {
        Method::Exact => None,
        Method::L1 { .. } => Some("l1"),
        Method::Linf { .. } => Some("linf"),
    };
    if let Some(method) = method {
        return Err(Error::MethodNeedsSphere { method, tws: name });
    }
    let object = object.ok_or(Error::NeedsObject { tws: name })?;
    let exact = match options.tws {
        Tws::OwsExact => Some(ows_ellipsoid::SampledOws::new(&object.ows)?),
        _ => None,
    };
    for_each_index(
        input.grasps.len(),
        options.threads,
        |i| evaluate_ows(input, i, options, object, exact.as_ref()),
        sink,
    )
}

/// A fingertip's contact geometry in words, lengths in mm, in its tip link's frame.
fn tip_text(tip: &hand_kinematics::Tip) -> String {
    use hand_kinematics::Tip;
    let v = |a: &[f64; 3]| format!("[{:.1}, {:.1}, {:.1}]", a[0] * 1e3, a[1] * 1e3, a[2] * 1e3);
    let d = |a: &[f64; 3]| format!("[{:.2}, {:.2}, {:.2}]", a[0], a[1], a[2]);
    match tip {
        Tip::Pad { point, normal, radius } => {
            format!("pad at {} mm facing {}, radius {:.1} mm", v(point), d(normal), radius * 1e3)
        }
        Tip::Sphere { center, radius } => format!("sphere at {} mm, radius {:.1} mm", v(center), radius * 1e3),
        Tip::Rounded { center, radius, normal, cone } => format!(
            "rounded at {} mm, radius {:.1} mm, within {:.0}° of {}",
            v(center),
            radius * 1e3,
            cone.to_degrees(),
            d(normal)
        ),
    }
}

fn verdict_of(q: &Quality) -> Verdict {
    match q {
        Quality::ForceClosure(_) => Verdict::ForceClosure,
        Quality::NotForceClosure(_) => Verdict::NotForceClosure,
        Quality::Undecided(_) => Verdict::Undecided,
    }
}

fn evaluate_ows(
    input: &QualityInput,
    index: usize,
    options: &QualityOptions,
    object: &ObjectContext,
    exact: Option<&ows_ellipsoid::SampledOws>,
) -> Result<QualityLine, Error> {
    let p = prepare(input, index)?;
    let ows_err = |source| Error::OwsGrasp { grasp: index, source };
    let start = Instant::now();
    let line = match exact {
        None => {
            let r = ows_ellipsoid::ows_quality(&p.grasp, p.friction, &object.ellipsoid, &options.config)
                .map_err(ows_err)?;
            report_line(index, &r, &options.config)
        }
        Some(exact) => {
            let t = exact.quality(&p.grasp, p.friction, &options.config).map_err(ows_err)?;
            task_line(index, &t)
        }
    };
    Ok(QualityLine { micros: start.elapsed().as_secs_f64() * 1e6, ..line })
}

/// Whether a line's bounds meet `config`'s tolerance: see [`QualityLine::converged`].
fn converged(verdict: Verdict, lower: f64, upper: f64, config: &QualityConfig) -> bool {
    match verdict {
        Verdict::NotForceClosure => true,
        Verdict::ForceClosure => config.converged(lower, upper),
        Verdict::Undecided => false,
    }
}

fn report_line(index: usize, r: &grasp::QualityReport, config: &QualityConfig) -> QualityLine {
    let b = r.quality.bounds();
    let verdict = verdict_of(&r.quality);
    QualityLine {
        index,
        force_closure: r.quality.is_force_closure(),
        verdict,
        lower: b.lower,
        upper: b.upper,
        converged: converged(verdict, b.lower, b.upper, config),
        iterations: r.iterations,
        vertices: r.n_vertices,
        facets: r.n_facets,
        worst_task: None,
        witness: match r.quality {
            Quality::NotForceClosure(w) => Some(w.direction.into()),
            _ => None,
        },
        micros: 0.0,
    }
}

fn task_line(index: usize, t: &wrench::TaskQuality) -> QualityLine {
    let verdict = match t.resists() {
        Some(true) => Verdict::ForceClosure,
        Some(false) => Verdict::NotForceClosure,
        None => Verdict::Undecided,
    };
    QualityLine {
        index,
        force_closure: verdict == Verdict::ForceClosure,
        verdict,
        lower: t.bounds.lower,
        upper: t.bounds.upper,
        converged: t.converged,
        iterations: t.iterations,
        vertices: t.n_vertices,
        facets: t.n_facets,
        worst_task: Some(t.unresisted.map_or(t.worst, |u| u.task)),
        witness: t.unresisted.map(|u| u.witness.direction.into()),
        micros: 0.0,
    }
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
            report_line(index, &r, &options.config)
        }
        Some(tasks) => {
            // Task wrenches are given in N and N·m: scale torques by 1/λ like the GWS.
            let lambda = p.reference.length();
            let scaled: Vec<Wrench> = tasks
                .iter()
                .map(|t| Wrench::new(t[0], t[1], t[2], t[3] / lambda, t[4] / lambda, t[5] / lambda))
                .collect();
            let gws = GraspWrenchSpace::checked(&p.grasp, p.friction, &p.reference).map_err(wrench_err)?;
            let tq = wrench::task_quality_of(&gws, options.method, &scaled, &options.config).map_err(wrench_err)?;
            task_line(index, &tq)
        }
    };
    Ok(QualityLine { micros: start.elapsed().as_secs_f64() * 1e6, ..line })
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

/// A hand as `grasp hand` reads it: a folder with `hand.toml`, a sidecar file, or a bare
/// URDF (file, or the only `.urdf` in a folder).
#[derive(Debug, Clone)]
pub struct LoadedHand {
    /// The model.
    pub model: hand_kinematics::HandModel,
    /// The sidecar's view, when there is one.
    pub hand: Option<hand_kinematics::Hand>,
}

impl LoadedHand {
    /// Loads a hand path.
    pub fn load(path: &str) -> Result<Self, HandError> {
        let p = std::path::Path::new(path);
        let sidecar = if p.is_dir() { p.join("hand.toml") } else { p.to_path_buf() };
        if sidecar.extension().is_some_and(|e| e == "toml") && sidecar.exists() {
            let hand = hand_kinematics::Hand::load(&sidecar)?;
            return Ok(Self { model: hand.model.clone(), hand: Some(hand) });
        }
        Ok(Self { model: hand_kinematics::HandModel::from_urdf_file(urdf_path(path)?)?, hand: None })
    }
}

/// The URDF at `path`: the file itself, or the one `.urdf` file in a folder.
pub fn urdf_path(path: &str) -> Result<std::path::PathBuf, HandError> {
    let p = std::path::Path::new(path);
    if !p.is_dir() {
        return Ok(p.to_path_buf());
    }
    let mut found: Vec<_> = std::fs::read_dir(p)
        .map_err(|source| hand_kinematics::Error::Io { path: path.to_string(), source })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.extension().is_some_and(|e| e == "urdf"))
        .collect();
    found.sort();
    match found.len() {
        1 => Ok(found.remove(0)),
        n => Err(HandError::NoUrdf { path: path.to_string(), found: n }),
    }
}

pub mod plan;

/// Errors of `grasp hand`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HandError {
    /// The model or sidecar failed.
    #[error(transparent)]
    Hand(#[from] hand_kinematics::Error),
    /// A folder without a sidecar must hold exactly one URDF.
    #[error("{path}: no hand.toml, and {found} .urdf files (need exactly one)")]
    NoUrdf { path: String, found: usize },
    /// A `--joints` entry that does not parse.
    #[error("--joints: {message}")]
    Joints { message: String },
    /// No leaf link with a movable joint above it and collision geometry: nothing to
    /// draft a finger from.
    #[error("robot {robot}: no leaf link with a movable joint above it and collision geometry to make a finger of")]
    NoFingers { robot: String },
}

/// One joint in `grasp hand info`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointInfo {
    /// Name.
    pub name: String,
    /// revolute, continuous, prismatic or fixed.
    pub kind: String,
    /// Lower limit (rad or m), when finite.
    pub lower: Option<f64>,
    /// Upper limit (rad or m), when finite.
    pub upper: Option<f64>,
    /// `(joint, multiplier, offset)` of a mimic joint.
    pub mimic: Option<(String, f64, f64)>,
    /// Parent and child links.
    pub parent: String,
    /// Child link.
    pub child: String,
}

/// What `grasp hand info` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandInfo {
    /// The robot (or sidecar) name.
    pub name: String,
    /// Link count.
    pub links: usize,
    /// Every joint.
    pub joints: Vec<JointInfo>,
    /// Independent DOF.
    pub dofs: usize,
    /// Movable joints, mimics included.
    pub movable: usize,
    /// Fingertips from the sidecar: `(finger, link, thumb, max force N, contact geometry)`.
    pub fingertips: Vec<(String, String, bool, f64, String)>,
    /// Leaf links: fingertip candidates when there is no sidecar.
    pub leaf_links: Vec<String>,
    /// For each fingertip link (each leaf link without a sidecar) with collision
    /// geometry: the point of that geometry farthest from the link's origin, in the link
    /// frame, in m. A URDF's link frame is at the joint, so this is where the finger ends:
    /// where a sidecar's fingertip belongs.
    #[serde(default)]
    pub far_ends: Vec<(String, [f64; 3])>,
    /// The sidecar's torsional friction length γ of soft fingertips, in m (0: point
    /// contacts, and without a sidecar).
    #[serde(default)]
    pub torsion: f64,
    /// Problems worth knowing: missing meshes, zero-range joints, no sidecar, a fingertip
    /// far from the end of its link's geometry, two fingers with point contacts.
    pub warnings: Vec<String>,
}

/// How much farther than its own radius a spherical or rounded fingertip's centre may lie
/// from the far end of its link's collision geometry before `hand info` warns that it is
/// not at the fingertip, in m.
pub const TIP_END_SLACK: f64 = 0.01;

/// Points of a collision shape's surface in its link's frame: a mesh's vertices, a
/// primitive's extreme points along its axes (and a cylinder's rim every 45°). `None`
/// when a mesh does not load (its warning comes from the missing-mesh check).
pub fn shape_points(shape: &hand_kinematics::Shape) -> Option<Vec<nalgebra::Point3<f64>>> {
    use hand_kinematics::Geometry;
    use nalgebra::Point3;
    let local: Vec<Point3<f64>> = match &shape.geometry {
        Geometry::Mesh { path, scale } => object::Mesh::load(path, object::LoadOptions::default())
            .ok()?
            .vertices()
            .iter()
            .map(|v| Point3::new(v.x * scale[0], v.y * scale[1], v.z * scale[2]))
            .collect(),
        Geometry::Box { size } => (0..8)
            .map(|i| {
                let sign = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
                Point3::new(sign(1) * size[0], sign(2) * size[1], sign(4) * size[2])
            })
            .collect(),
        Geometry::Sphere { radius } => {
            let r = *radius;
            vec![
                Point3::new(r, 0.0, 0.0),
                Point3::new(-r, 0.0, 0.0),
                Point3::new(0.0, r, 0.0),
                Point3::new(0.0, -r, 0.0),
                Point3::new(0.0, 0.0, r),
                Point3::new(0.0, 0.0, -r),
            ]
        }
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            let cap = if matches!(shape.geometry, Geometry::Capsule { .. }) { *radius } else { 0.0 };
            let h = 0.5 * length;
            let mut points = vec![Point3::new(0.0, 0.0, h + cap), Point3::new(0.0, 0.0, -h - cap)];
            for k in 0..8 {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                for z in [-h, h] {
                    points.push(Point3::new(radius * a.cos(), radius * a.sin(), z));
                }
            }
            points
        }
    };
    Some(local.iter().map(|p| shape.origin * p).collect())
}

/// The finger that ends in link `link`, in that link's frame: the points of the collision
/// geometry on `link` and on the links fixed to it up to the nearest movable joint, and
/// that joint's frame's origin (a URDF link frame sits at its joint).
fn finger_geometry(
    model: &hand_kinematics::HandModel,
    link: usize,
) -> (Vec<nalgebra::Point3<f64>>, nalgebra::Point3<f64>) {
    use hand_kinematics::JointKind;
    // `link_from_at` takes points from the frame of link `at`, on the way up through
    // fixed joints, to `link`'s.
    let mut link_from_at = nalgebra::Isometry3::identity();
    let mut at = link;
    let mut points = Vec::new();
    loop {
        let l = &model.links()[at];
        points.extend(l.collision.iter().filter_map(shape_points).flatten().map(|p| link_from_at * p));
        match l.parent_joint.map(|j| &model.joints()[j]) {
            Some(j) if j.kind == JointKind::Fixed => {
                // A joint's origin takes its child's frame to its parent's.
                link_from_at *= j.origin.inverse();
                at = j.parent;
            }
            _ => break,
        }
    }
    (points, link_from_at * nalgebra::Point3::origin())
}

/// Where the finger that ends in link `link` ends, in that link's frame: the point of
/// its geometry ([`finger_geometry`]) farthest from the nearest movable joint; `None`
/// without collision geometry.
fn far_end(model: &hand_kinematics::HandModel, link: usize) -> Option<[f64; 3]> {
    let (points, joint) = finger_geometry(model, link);
    points.iter().max_by(|a, b| (*a - joint).norm().total_cmp(&(*b - joint).norm())).map(|p| [p.x, p.y, p.z])
}

/// The length of a finger's end that [`draft_sidecar`] measures the fingertip's
/// thickness over, in m.
pub const TIP_SECTION: f64 = 0.015;

/// The range [`draft_sidecar`] keeps a fingertip sphere's radius within, in m.
pub const TIP_RADIUS_RANGE: (f64, f64) = (0.003, 0.015);

/// How far a leaf link's far end may wander, over random configurations, in the frame
/// of a link on another finger's way to the root for [`draft_sidecar`] to take the leaf
/// for a linkage bar pinned there, in m. A Robotiq 2F-85's inner knuckles wander 2.4 mm
/// in their inner fingers' frames (the far end is a little off the pin); no finger of the
/// Barrett BH282, Schunk SDH, Allegro, Franka or bundled hands wanders less than about
/// 20 mm in any link off its own way to the root.
pub const LINKAGE_SPREAD: f64 = 0.005;

/// The torsional friction length a drafted two-finger (parallel-jaw) sidecar gives its
/// pads, in m: (2/3)·μ·a for a 6 mm contact patch at μ = 0.5, the bundled parallel jaw's.
pub const DRAFT_TORSION: f64 = 0.002;

/// A fingertip as [`draft_sidecar`] finds it, in its link's frame (m).
struct DraftTip {
    link: usize,
    /// The sphere's centre.
    centre: nalgebra::Point3<f64>,
    radius: f64,
    /// The far end of the finger's geometry.
    end: nalgebra::Point3<f64>,
    /// The geometry's points within [`TIP_SECTION`] of the end.
    section: Vec<nalgebra::Point3<f64>>,
}

/// A draft `hand.toml` for a bare URDF (`urdf` is the path written into it), as TOML
/// text with comments. Every leaf link with a movable joint on its way to the root is a
/// finger, with a spherical tip at the finger's end: the point of its collision geometry
/// farthest from its last movable joint, one radius short of it along the
/// finger's axis (joint to end) and on the centre line of the geometry's last
/// [`TIP_SECTION`]; the radius is half that section's thinner extent across the axis (on
/// its principal axes), within [`TIP_RADIUS_RANGE`]. The
/// thumb is the one finger not coupled to another by a mimic joint when all the others
/// are (a Barrett's or an SDH's spread), and otherwise the finger whose tip lies farthest
/// from the other tips' centroid on average over 256 random configurations. Fingertip forces are 10 N; the contact
/// distances run from the largest tip diameter to the largest tip distance over 256
/// random configurations.
///
/// A leaf link whose far end stays within [`LINKAGE_SPREAD`] of one place in the frame
/// of a link on another finger's way to the root is a bar of a closed linkage that the
/// URDF left open (a Robotiq's inner knuckle, pinned to its inner finger), not a finger.
/// A hand left with two fingers is taken for a parallel-jaw gripper: each tip is a pad
/// facing the other finger (the mean direction to the other tip over the
/// configurations, in the tip link's frame), on its geometry's inner face at the end
/// section, with soft fingers of torsional friction [`DRAFT_TORSION`] and contact
/// distances from 0. A starting point to check (`grasp hand info`, `grasp hand fk`),
/// not a verified model.
pub fn draft_sidecar(model: &hand_kinematics::HandModel, urdf: &str) -> Result<String, HandError> {
    use hand_kinematics::JointKind;
    use nalgebra::{Point3, Vector3};
    let movable_above = |mut l: usize| loop {
        match model.links()[l].parent_joint.map(|j| &model.joints()[j]) {
            Some(j) if j.kind != JointKind::Fixed => return true,
            Some(j) => l = j.parent,
            None => return false,
        }
    };
    let mut tips: Vec<DraftTip> = Vec::new();
    for l in model.leaf_links().into_iter().filter(|&l| movable_above(l)) {
        let (points, joint) = finger_geometry(model, l);
        let Some(end) = points.iter().copied().max_by(|a, b| (a - joint).norm().total_cmp(&(b - joint).norm())) else {
            continue;
        };
        let Some(axis) = (end - joint).try_normalize(1e-9) else { continue };
        // The section's points across the axis, on its principal axes: the thinner
        // extent is the tip's diameter.
        let side = if axis.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let e1 = axis.cross(&side).normalize();
        let e2 = axis.cross(&e1);
        let across: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| (end - *p).dot(&axis) <= TIP_SECTION)
            .map(|p| ((p - joint).dot(&e1), (p - joint).dot(&e2)))
            .collect();
        let n = across.len().max(1) as f64;
        let (m1, m2) = across.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
        let (sxx, sxy, syy) = across.iter().fold((0.0, 0.0, 0.0), |(a, b, c), &(x, y)| {
            (a + (x - m1) * (x - m1), b + (x - m1) * (y - m2), c + (y - m2) * (y - m2))
        });
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let (c, s) = (angle.cos(), angle.sin());
        // The section's extent along a unit direction (u₁, u₂) across the axis.
        let range = |u: (f64, f64)| {
            across.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(x, y)| {
                let v = u.0 * x + u.1 * y;
                (lo.min(v), hi.max(v))
            })
        };
        let (r1, r2) = (range((c, s)), range((-s, c)));
        let radius = (0.5 * (r1.1 - r1.0).min(r2.1 - r2.0)).clamp(TIP_RADIUS_RANGE.0, TIP_RADIUS_RANGE.1);
        // On the section's centre line, a radius short of the end.
        let (mid1, mid2) = (0.5 * (r1.0 + r1.1), 0.5 * (r2.0 + r2.1));
        let across_centre = (e1 * c + e2 * s) * mid1 + (e2 * c - e1 * s) * mid2;
        let along = (end - joint).dot(&axis) - radius;
        let section = points.iter().copied().filter(|p| (end - *p).dot(&axis) <= TIP_SECTION).collect();
        tips.push(DraftTip { link: l, centre: joint + axis * along + across_centre, radius, end, section });
    }
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x7369_6465);
    let configurations: Vec<Vec<nalgebra::Isometry3<f64>>> =
        (0..256).filter_map(|_| model.forward(&model.random_configuration(&mut rng)).ok()).collect();
    // Linkage bars: a leaf whose far end is pinned in another finger's link.
    let ancestors = |mut l: usize| {
        let mut up = vec![l];
        while let Some(j) = model.links()[l].parent_joint {
            l = model.joints()[j].parent;
            up.push(l);
        }
        up
    };
    let paths: Vec<Vec<usize>> = tips.iter().map(|t| ancestors(t.link)).collect();
    let pinned = |i: usize, k: usize| {
        let (l, end) = (tips[i].link, tips[i].end);
        paths[k].iter().filter(|m| !paths[i].contains(m)).any(|&m| {
            let seen: Vec<Point3<f64>> = configurations.iter().map(|p| p[m].inverse() * (p[l] * end)).collect();
            let mean = seen.iter().map(|p| p.coords).sum::<Vector3<f64>>() / seen.len().max(1) as f64;
            !seen.is_empty() && seen.iter().all(|p| (p.coords - mean).norm() <= LINKAGE_SPREAD)
        })
    };
    // Farthest-reaching leaves first (a bar is shorter than the finger it is pinned to,
    // and two leaves that move as one would otherwise each be pinned to the other).
    let reach = |i: usize| {
        configurations.iter().map(|p| (p[tips[i].link] * tips[i].end).coords.norm()).sum::<f64>()
            / configurations.len().max(1) as f64
    };
    let mut order: Vec<usize> = (0..tips.len()).collect();
    order.sort_by(|&a, &b| reach(b).total_cmp(&reach(a)));
    let mut bars = vec![false; tips.len()];
    for (n, &i) in order.iter().enumerate() {
        bars[i] = order[..n].iter().any(|&k| !bars[k] && pinned(i, k));
    }
    let names: Vec<&str> =
        tips.iter().zip(&bars).filter(|(_, b)| **b).map(|(t, _)| model.links()[t.link].name.as_str()).collect();
    let mut kept = bars.iter();
    tips.retain(|_| !kept.next().is_some_and(|&b| b));
    if tips.is_empty() {
        return Err(HandError::NoFingers { robot: model.name().to_string() });
    }
    let at = |poses: &[nalgebra::Isometry3<f64>], t: &DraftTip| poses[t.link] * t.centre;
    // A parallel jaw: each pad faces the other tip, on its section's inner face.
    let jaw = tips.len() == 2;
    let pads: Vec<(Point3<f64>, Vector3<f64>)> = if jaw {
        (0..2)
            .map(|i| {
                let (me, other) = (&tips[i], &tips[1 - i]);
                let toward: Vector3<f64> = configurations
                    .iter()
                    .filter_map(|p| ((p[me.link].inverse() * at(p, other)) - me.centre).try_normalize(1e-9))
                    .sum();
                let d = toward.try_normalize(1e-9).unwrap_or_else(Vector3::x);
                let face = me.section.iter().map(|p| p.coords.dot(&d)).fold(f64::NEG_INFINITY, f64::max);
                let face = if face.is_finite() { face } else { me.centre.coords.dot(&d) };
                (me.centre + d * (face - me.centre.coords.dot(&d)), d)
            })
            .collect()
    } else {
        Vec::new()
    };
    // Over random configurations: the largest tip distance, and each tip's mean distance
    // from the other tips' centroid.
    let mut span = 0.0f64;
    let mut apart = vec![0.0f64; tips.len()];
    for poses in &configurations {
        let c: Vec<Point3<f64>> = tips.iter().map(|t| at(poses, t)).collect();
        let sum: Vector3<f64> = c.iter().map(|p| p.coords).sum();
        for (i, a) in c.iter().enumerate() {
            for b in &c[i + 1..] {
                span = span.max((a - b).norm());
            }
            if c.len() > 1 {
                apart[i] += (a.coords - (sum - a.coords) / (c.len() - 1) as f64).norm();
            }
        }
    }
    // A hand whose fingers but one are coupled to another finger (a Barrett's or an SDH's
    // spread, one joint mimicking one on another finger's chain) has that one as its
    // thumb; otherwise the tip that lies apart is.
    let chains: Vec<Vec<usize>> = tips.iter().map(|t| model.joints_above(t.link)).collect();
    let leader = |j: usize| model.joints()[j].mimic.map_or(j, |m| m.joint);
    let own = |x: usize, y: usize| -> Vec<usize> {
        chains[x].iter().copied().filter(|j| !chains[y].contains(j)).map(leader).collect()
    };
    let coupled = |a: usize, b: usize| {
        let theirs = own(b, a);
        own(a, b).iter().any(|j| theirs.contains(j))
    };
    let alone: Vec<usize> = (0..tips.len()).filter(|&a| !(0..tips.len()).any(|b| b != a && coupled(a, b))).collect();
    let thumb = match alone[..] {
        [one] if tips.len() >= 3 => one,
        _ => (0..tips.len()).max_by(|&a, &b| apart[a].total_cmp(&apart[b])).unwrap_or(0),
    };
    let widest = tips.iter().map(|t| t.radius).fold(0.0, f64::max);
    let mm = |v: f64| v * 1e3;
    let mut t = format!(
        "# Draft sidecar for {urdf}, written by `grasp hand sidecar`: check every value.\n\
         # Each finger is a leaf link with a movable joint above it (but for linkage bars\n\
         # pinned to another finger); its tip is a sphere at the end of the link's collision\n\
         # geometry, or with two fingers a pad on its inner face. The thumb is the one finger\n\
         # no mimic joint couples to another, or else the one whose tip lies apart.\n\
         name = {:?}\nurdf = {urdf:?}\n",
        model.name()
    );
    if !names.is_empty() {
        t += &format!("# Not fingers: {}, pinned to another finger's link (a closed linkage).\n", names.join(", "));
    }
    if jaw {
        t += &format!(
            "# Two fingers: a parallel jaw, which point contacts can never make hold an object;\n\
             # soft pads resist a twist about their normals of up to torsion × normal force (m).\n\
             torsion = {DRAFT_TORSION}\n"
        );
    }
    for (k, DraftTip { link: l, centre: c, radius: r, .. }) in tips.iter().enumerate() {
        let name = &model.links()[*l].name;
        t += &format!(
            "\n[[fingers]]\nname = {name:?}\ntip_link = {name:?}\nthumb = {}\nmax_force = 10.0   # N\n",
            k == thumb
        );
        t += &match pads.get(k) {
            Some((p, n)) => format!(
                "# the pad on the inner face of the link's last {:.0} mm, facing the other finger (m)\n\
                 tip = {{ kind = \"pad\", point = [{:.4}, {:.4}, {:.4}], normal = [{:.3}, {:.3}, {:.3}], radius = {:.4} }}\n",
                mm(TIP_SECTION),
                p.x,
                p.y,
                p.z,
                n.x,
                n.y,
                n.z,
                r
            ),
            None => format!(
                "# the sphere's centre {:.1} mm from the end of the link's geometry, in the link frame (m)\n\
                 tip = {{ kind = \"sphere\", center = [{:.4}, {:.4}, {:.4}], radius = {:.4} }}\n",
                mm(*r),
                c.x,
                c.y,
                c.z,
                r
            ),
        };
    }
    let (least, why) = if jaw {
        (0.0, "pads close on any thickness")
    } else {
        (2.0 * widest, "the widest tip's diameter (two tips side by side)")
    };
    t += &format!(
        "\n[constraints]\n\
         min_contact_distance = {least:.4}   # m: {why}\n\
         max_contact_distance = {:.4}   # m: the largest tip distance over 256 random configurations\n",
        span
    );
    Ok(t)
}

impl HandInfo {
    /// Collects the facts.
    pub fn new(h: &LoadedHand) -> Self {
        use hand_kinematics::JointKind;
        let m = &h.model;
        let name_of = |l: usize| m.links()[l].name.clone();
        let joints: Vec<JointInfo> = m
            .joints()
            .iter()
            .map(|j| JointInfo {
                name: j.name.clone(),
                kind: format!("{:?}", j.kind).to_lowercase(),
                lower: j.lower.is_finite().then_some(j.lower).filter(|_| j.kind != JointKind::Fixed),
                upper: j.upper.is_finite().then_some(j.upper).filter(|_| j.kind != JointKind::Fixed),
                mimic: j.mimic.map(|mm| (m.joints()[mm.joint].name.clone(), mm.multiplier, mm.offset)),
                parent: name_of(j.parent),
                child: name_of(j.child),
            })
            .collect();
        let mut warnings = Vec::new();
        for j in m.joints() {
            if matches!(j.kind, JointKind::Revolute | JointKind::Prismatic) && j.lower == j.upper {
                warnings.push(format!("joint {} has a zero range [{}, {}]", j.name, j.lower, j.upper));
            }
        }
        for l in m.links() {
            for s in l.collision.iter().chain(&l.visual) {
                if let hand_kinematics::Geometry::Mesh { path, .. } = &s.geometry
                    && !path.exists()
                {
                    warnings.push(format!("link {}: mesh {} is missing", l.name, path.display()));
                }
            }
        }
        if h.hand.is_none() {
            warnings.push("no hand.toml sidecar: the leaf links are fingertip candidates".into());
        }
        let tip_links: Vec<usize> = match &h.hand {
            Some(hand) => hand.fingers.iter().map(|f| f.link).collect(),
            None => m.leaf_links(),
        };
        let mut far_ends = Vec::new();
        for &l in &tip_links {
            if far_ends.iter().any(|(name, _)| name == &m.links()[l].name) {
                continue;
            }
            if let Some(end) = far_end(m, l) {
                far_ends.push((m.links()[l].name.clone(), end));
            }
        }
        // A spherical or rounded fingertip models the finger's end (a pad may lie anywhere
        // along the phalanx).
        for f in h.hand.iter().flat_map(|hand| &hand.fingers) {
            if matches!(f.spec.tip, hand_kinematics::Tip::Pad { .. }) {
                continue;
            }
            let Some((_, end)) = far_ends.iter().find(|(name, _)| name == &f.spec.tip_link) else { continue };
            let gap = (nalgebra::Vector3::from(*end) - f.tip_point()).norm();
            if gap > f.tip_offset() + TIP_END_SLACK {
                let mm = |a: [f64; 3]| format!("[{:.1}, {:.1}, {:.1}] mm", a[0] * 1e3, a[1] * 1e3, a[2] * 1e3);
                warnings.push(format!(
                    "finger {}: its tip at {} is {:.0} mm from the far end of link {}'s collision geometry ({}); \
                     a URDF link frame is at its joint, so the fingertip may belong nearer that end",
                    f.spec.name,
                    mm(f.tip_point().into()),
                    gap * 1e3,
                    f.spec.tip_link,
                    mm(*end)
                ));
            }
        }
        // Two point contacts lie on a line, about which they exert no torque.
        if h.hand.as_ref().is_some_and(|x| x.fingers.len() == 2 && x.torsion == 0.0) {
            warnings.push(
                "two fingers with point contacts can never hold an object (nothing resists a twist about the line \
                 between them): set `torsion` (m) in hand.toml, or pass --torsion, for soft pads"
                    .into(),
            );
        }
        Self {
            name: h.hand.as_ref().map_or_else(|| m.name().to_string(), |x| x.name.clone()),
            links: m.links().len(),
            movable: m.joints().iter().filter(|j| j.kind != JointKind::Fixed).count(),
            dofs: m.n_dofs(),
            joints,
            fingertips: h.hand.as_ref().map_or_else(Vec::new, |x| {
                x.fingers
                    .iter()
                    .map(|f| {
                        let (name, link) = (f.spec.name.clone(), f.spec.tip_link.clone());
                        (name, link, f.spec.thumb, f.spec.max_force, tip_text(&f.spec.tip))
                    })
                    .collect()
            }),
            leaf_links: m.leaf_links().into_iter().map(name_of).collect(),
            far_ends,
            torsion: h.hand.as_ref().map_or(0.0, |x| x.torsion),
            warnings,
        }
    }

    /// A human-readable summary.
    pub fn text(&self) -> String {
        let mut s =
            format!("hand {}: {} links, {} movable joints, {} DOF\n", self.name, self.links, self.movable, self.dofs);
        for j in &self.joints {
            let range = match (j.lower, j.upper) {
                (Some(lo), Some(hi)) => format!(" [{lo:.4}, {hi:.4}]"),
                _ => String::new(),
            };
            let mimic = j.mimic.as_ref().map_or(String::new(), |(t, k, o)| format!(" mimics {t} ×{k} {o:+}"));
            s += &format!("  joint {:28} {:10}{range}{mimic}  {} -> {}\n", j.name, j.kind, j.parent, j.child);
        }
        for (f, l, thumb, force, tip) in &self.fingertips {
            s += &format!("  finger {f:10} tip {l}{} max {force} N, {tip}\n", if *thumb { " (thumb)" } else { "" });
        }
        if self.torsion > 0.0 {
            s += &format!(
                "  soft fingertips: torsional friction {:.1} mm (a moment of at most γ·f_n about each contact normal)\n",
                self.torsion * 1e3
            );
        }
        s += &format!("  leaf links: {}\n", self.leaf_links.join(", "));
        for (link, e) in &self.far_ends {
            s += &format!(
                "  link {link} ends at [{:.1}, {:.1}, {:.1}] mm (its collision geometry's farthest point from the link frame)\n",
                e[0] * 1e3,
                e[1] * 1e3,
                e[2] * 1e3
            );
        }
        for w in &self.warnings {
            s += &format!("  warning: {w}\n");
        }
        s
    }
}

/// Parses `--joints`: either `name=value` pairs (others 0) or one value per DOF in order,
/// comma-separated.
pub fn parse_joints(model: &hand_kinematics::HandModel, text: &str) -> Result<Vec<f64>, HandError> {
    let mut q = vec![0.0; model.n_dofs()];
    if text.trim().is_empty() {
        return Ok(q);
    }
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    let num = |s: &str| s.parse::<f64>().map_err(|_| HandError::Joints { message: format!("{s:?} is not a number") });
    if items.iter().all(|i| i.contains('=')) {
        for i in items {
            let (name, v) = i.split_once('=').expect("checked");
            let j = model.joint_index(name.trim())?;
            let dof = model.joints()[j]
                .dof
                .ok_or_else(|| HandError::Joints { message: format!("{name} is not an independent joint") })?;
            q[dof] = num(v.trim())?;
        }
    } else {
        if items.len() != q.len() {
            return Err(HandError::Joints { message: format!("{} values for {} DOF", items.len(), q.len()) });
        }
        for (k, i) in items.iter().enumerate() {
            q[k] = num(i)?;
        }
    }
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn run(
        n: usize,
        threads: usize,
        f: impl Fn(usize) -> Result<usize, Error> + Sync,
    ) -> (Vec<usize>, Result<(), Error>) {
        let mut got = Vec::new();
        let r = for_each_index(n, threads, f, &mut |i| {
            got.push(i);
            Ok(())
        });
        (got, r)
    }

    /// An early failure stops the workers soon, the first failure by index is the one
    /// reported, and every result before it has been handed on, on any number of threads.
    #[test]
    fn a_failure_stops_the_workers() {
        for threads in [1, 2, 4] {
            for bad in [3, STREAM_BLOCK + 3] {
                let calls = AtomicUsize::new(0);
                let (got, r) = run(100_000, threads, |i| {
                    calls.fetch_add(1, Ordering::Relaxed);
                    if i == bad || i == bad + 2 { Err(Error::MissingMu { grasp: i }) } else { Ok(i) }
                });
                assert!(matches!(r, Err(Error::MissingMu { grasp }) if grasp == bad), "{threads} threads: {r:?}");
                assert_eq!(got, (0..bad).collect::<Vec<_>>(), "{threads} threads");
                let calls = calls.load(Ordering::Relaxed);
                assert!(calls < bad + 1000, "{threads} threads: {calls} calls");
            }
        }
        let (all, r) = run(3 * STREAM_BLOCK + 7, 3, |i| Ok(2 * i));
        assert!(r.is_ok());
        assert_eq!(all, (0..3 * STREAM_BLOCK + 7).map(|i| 2 * i).collect::<Vec<_>>());
    }

    /// A sink that fails stops the run within the block it failed in.
    #[test]
    fn a_failing_sink_stops_the_run() {
        for threads in [1, 2] {
            let calls = AtomicUsize::new(0);
            let mut seen = 0;
            let r = for_each_index(
                100 * STREAM_BLOCK,
                threads,
                |i| {
                    calls.fetch_add(1, Ordering::Relaxed);
                    Ok(i)
                },
                &mut |i| {
                    seen += 1;
                    if i == 10 { Err(Error::Output(std::io::Error::other("closed"))) } else { Ok(()) }
                },
            );
            assert!(matches!(r, Err(Error::Output(_))), "{threads} threads: {r:?}");
            assert_eq!(seen, 11);
            assert_eq!(calls.load(Ordering::Relaxed), STREAM_BLOCK, "{threads} threads");
        }
    }
}
