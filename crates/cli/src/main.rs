//! `grasp`: grasp analysis from the command line.

use clap::{Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::process::ExitCode;
use wrench::{EdgeConvention, QualityConfig};

#[derive(Parser)]
#[command(name = "grasp", version, about = "Grasp analysis for multi-fingered hands (Borst, Fischer and Hirzinger)")]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    /// The exact GWS (eq. 6.3) by the incremental algorithm of §6.3.3.
    Exact,
    /// Ferrari–Canny ε on DGWS_Q1, eq. (6.9).
    L1,
    /// Ferrari–Canny ε on DGWS_Q2, eq. (6.10).
    Linf,
}

#[derive(Clone, Copy, ValueEnum)]
enum TwsArg {
    /// The unit ball in wrench space.
    Sphere,
    /// The file's "task_wrenches".
    Wrenches,
    /// The object's OWS through its enclosing ellipsoid (needs --object).
    Ows,
    /// The object's OWS and gravity through the ellipsoid (needs --object, a closed mesh).
    #[value(name = "ows+gravity")]
    OwsGravity,
    /// The object's sampled OWS, exactly (needs --object; slower).
    OwsExact,
}

#[derive(Clone, Copy, ValueEnum)]
enum ConventionArg {
    /// Unit-norm cone edges, as in the chapter.
    UnitNorm,
    /// Unit normal component, ‖f‖ = √(1+μ²), as GraspIt! and Dex-Net.
    UnitNormal,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluates the grasps of a JSON file; prints one JSON object a line.
    Quality {
        /// The grasp file (see README.md for the schema).
        #[arg(long)]
        input: String,
        /// The GWS model.
        #[arg(long, value_enum, default_value = "exact")]
        method: MethodArg,
        /// Friction cone edges for l1 and linf, 3 to 1,024 [default: 8].
        #[arg(long)]
        edges: Option<usize>,
        /// How linearised cone edges are scaled, for l1 and linf [default: unit-norm].
        #[arg(long, value_enum)]
        convention: Option<ConventionArg>,
        /// The task wrench space.
        #[arg(long, value_enum, default_value = "sphere")]
        tws: TwsArg,
        /// Relative tolerance of the exact algorithm's bounds.
        #[arg(long, default_value_t = wrench::quality::DEFAULT_REL_TOL)]
        rel_tol: f64,
        /// The object mesh (OBJ, STL, PLY or COLLADA) the contacts lie on, for the OWS task spaces.
        #[arg(long)]
        object: Option<String>,
        #[command(flatten)]
        object_options: ObjectArgs,
        /// Worker threads (0: one per core); the lines keep the file's order.
        #[arg(long, default_value_t = 0)]
        threads: usize,
    },
    /// Hand models.
    Hand {
        #[command(subcommand)]
        command: HandCommand,
    },
    /// Plans precision grasps (chapter §6.6); with no arguments, the DLR Hand II on the glass.
    Plan(Box<PlanArgs>),
    /// Object meshes.
    Object {
        #[command(subcommand)]
        command: ObjectCommand,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum PlanTws {
    /// Q_BF against the OWS ellipsoid (needs a closed mesh).
    Ows,
    /// The unit wrench ball.
    Sphere,
}

#[derive(Clone, Copy, ValueEnum)]
enum GeneratorArg {
    /// One contact per finger, found by posing the hand (fingertips snapped to the surface).
    Hand,
    /// Independent uniform contacts (the chapter's generator).
    Uniform,
}

#[derive(clap::Args)]
struct PlanArgs {
    /// The hand folder (URDF and hand.toml).
    #[arg(long, default_value = "hands/dlr_hand_ii")]
    hand: String,
    /// The object mesh (OBJ, STL, PLY, DAE).
    #[arg(long, default_value = "objects/glass.obj")]
    object: String,
    /// Coordinate scale of the mesh file (0.001 for mm).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Stop after this many accepted grasps.
    #[arg(long, default_value_t = 5)]
    grasps: usize,
    /// The seed: the same seed gives the same grasps.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop after this much time (2s, 500ms, 1m).
    #[arg(long, default_value = "10s")]
    time_limit: String,
    /// Stop after this many candidates.
    #[arg(long, default_value_t = 1_000_000)]
    max_candidates: u64,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Friction coefficient.
    #[arg(long, default_value_t = 0.5)]
    mu: f64,
    /// Soft fingers: torsional friction length γ in m, a moment about each contact normal
    /// of at most γ·f_n (default: the hand sidecar's `torsion`, else 0, point contacts).
    #[arg(long)]
    torsion: Option<f64>,
    /// The task wrench space of the quality stage.
    #[arg(long, value_enum, default_value = "ows")]
    tws: PlanTws,
    /// Accept only grasps with Q certified above this (default: force closure, Q > 0).
    #[arg(long)]
    min_quality: Option<f64>,
    /// Accept only grasps better than the object's human-like grasp (OBJECT.human.json, or this file).
    #[arg(long, num_args = 0..=1, default_missing_value = "")]
    better_than_human: Option<String>,
    /// Smallest distance of a contact from a sharp edge, in m.
    #[arg(long, default_value_t = 0.005)]
    edge_distance: f64,
    /// The contact generator.
    #[arg(long, value_enum, default_value = "hand")]
    generator: GeneratorArg,
    /// Skip the collision stage.
    #[arg(long)]
    no_collision: bool,
    /// The object stands on a table that no link may reach below: at its lowest point,
    /// or at this height in m (object frame, after --scale).
    #[arg(long, num_args = 0..=1, default_missing_value = "base")]
    table: Option<String>,
    /// Write the plan as JSON here.
    #[arg(long)]
    output: Option<String>,
    /// Write the rejected candidates (stage, reason, contacts) as JSON lines here.
    #[arg(long)]
    rejected: Option<String>,
    /// Draw the best grasp (object, posed hand, friction cones) to this PNG.
    #[arg(long)]
    render: Option<String>,
    /// Export the same scene as glTF 2.0 (.gltf, buffers embedded).
    #[arg(long)]
    gltf: Option<String>,
}

#[derive(clap::Args)]
struct ObjectArgs {
    /// Coordinate scale of the mesh file (0.001 for mm).
    #[arg(long, default_value_t = ObjectArgs::SCALE)]
    scale: f64,
    /// OWS surface samples.
    #[arg(long, default_value_t = ObjectArgs::SAMPLES)]
    samples: usize,
    /// Seed of the OWS samples.
    #[arg(long, default_value_t = ObjectArgs::SEED)]
    seed: u64,
    /// Density for the gravity term, in kg/m³.
    #[arg(long, default_value_t = ObjectArgs::DENSITY)]
    density: f64,
    /// Weight c of gravity against a unit disturbance (eq. 6.5), in 1/N.
    #[arg(long, default_value_t = ObjectArgs::GRAVITY_WEIGHT)]
    gravity_weight: f64,
}

impl ObjectArgs {
    const SCALE: f64 = 1.0;
    const SAMPLES: usize = 5000;
    const SEED: u64 = 1;
    const DENSITY: f64 = 1000.0;
    const GRAVITY_WEIGHT: f64 = 1.0;

    /// The options set away from their defaults, among the mesh's own (`all`) or only
    /// the gravity term's.
    fn changed(&self, all: bool) -> Vec<&'static str> {
        [
            ("--scale", self.scale != Self::SCALE, false),
            ("--samples", self.samples != Self::SAMPLES, false),
            ("--seed", self.seed != Self::SEED, false),
            ("--density", self.density != Self::DENSITY, true),
            ("--gravity-weight", self.gravity_weight != Self::GRAVITY_WEIGHT, true),
        ]
        .into_iter()
        .filter(|&(_, changed, gravity)| changed && (all || gravity))
        .map(|(name, ..)| name)
        .collect()
    }
}

#[derive(Subcommand)]
enum HandCommand {
    /// Prints a hand: links, joints, DOF, fingertips and warnings.
    Info {
        /// A hand folder (with hand.toml), a sidecar, or a URDF.
        path: String,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Prints a draft hand.toml for a bare URDF: a spherical tip at the end of each leaf
    /// link, a guessed thumb, 10 N per finger and contact distances from the hand's
    /// reach. Check it before use.
    Sidecar {
        /// A URDF, or a folder holding exactly one.
        path: String,
    },
    /// Prints the fingertip poses (the leaf links' without a sidecar) for joint values.
    Fk {
        /// A hand folder (with hand.toml), a sidecar, or a URDF.
        path: String,
        /// `name=value,...` (others 0) or one value per DOF in order; rad or m.
        #[arg(long, default_value = "")]
        joints: String,
    },
}

#[derive(Subcommand)]
enum ObjectCommand {
    /// Prints a mesh's facts: size, validity, mass properties, OWS torque ellipsoid, sharp edges.
    Info {
        /// The mesh file (OBJ, STL, PLY or COLLADA `.dae`).
        file: String,
        #[command(flatten)]
        object_options: ObjectArgs,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

/// Set once a write to standard output met a reader that had closed the pipe.
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Writes to standard output, which a reader may close early (`grasp plan | head -1`).
/// From then on what is printed is dropped and the run goes on, so that a plan still
/// writes its files; `print!` would panic. Other write errors are returned.
fn say(text: std::fmt::Arguments) -> Result<(), cli::Error> {
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut stdout = std::io::stdout().lock();
    match stdout.write_fmt(text).and_then(|()| stdout.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        r => r.map_err(cli::Error::Output),
    }
}

/// Writes a line to standard error. `eprintln!` would panic on a reader that closed
/// the pipe (`grasp plan 2>&1 | head -1`); here a failed write is dropped, since a
/// warning or an error message has nowhere else to go, and the run and its exit code
/// are kept.
fn tell(text: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// `eprintln!` through [`tell`].
macro_rules! tell {
    ($($arg:tt)*) => { tell(format_args!($($arg)*)) };
}

/// `print!` through [`say`].
macro_rules! say {
    ($($arg:tt)*) => { say(format_args!($($arg)*)) };
}

/// `println!` through [`say`].
macro_rules! sayln {
    ($($arg:tt)*) => { say(format_args!("{}\n", format_args!($($arg)*))) };
}

fn object_options(a: &ObjectArgs, gravity: bool, reference: Option<[f64; 3]>) -> cli::ObjectOptions {
    cli::ObjectOptions {
        scale: a.scale,
        samples: a.samples,
        seed: a.seed,
        reference,
        gravity: gravity.then_some((a.density, a.gravity_weight)),
    }
}

fn write(path: &str, text: &str) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}"))?;
    Ok(())
}

fn plan(a: &PlanArgs) -> Result<(), Box<dyn std::error::Error>> {
    let time_limit = cli::plan::parse_duration(&a.time_limit)?;
    let hand = cli::plan::bundled(&a.hand);
    let object = cli::plan::bundled(&a.object);
    let min_quality = match (&a.better_than_human, a.min_quality) {
        (Some(_), Some(_)) => return Err("give --min-quality or --better-than-human, not both".into()),
        (Some(f), None) if f.is_empty() => planner::MinQuality::Human(cli::plan::human_file(&object)),
        (Some(f), None) => planner::MinQuality::Human(f.into()),
        (None, Some(v)) => planner::MinQuality::Value(v),
        (None, None) => planner::MinQuality::ForceClosure,
    };
    let options = planner::SetupOptions {
        mu: a.mu,
        torsion: a.torsion,
        scale: a.scale,
        tws: match a.tws {
            PlanTws::Ows => planner::TaskSpace::Ows,
            PlanTws::Sphere => planner::TaskSpace::Sphere,
        },
        min_quality,
        edge_distance: a.edge_distance,
        generator: match a.generator {
            GeneratorArg::Hand => planner::Generator::Hand,
            GeneratorArg::Uniform => planner::Generator::Uniform,
        },
        no_collision: a.no_collision,
        table: match a.table.as_deref() {
            None => planner::Table::None,
            Some("base") => planner::Table::Base,
            Some(z) => {
                planner::Table::At(z.parse().map_err(|_| format!("--table takes a height in m or nothing, got {z:?}"))?)
            }
        },
        ..planner::SetupOptions::default()
    };
    let config = planner::PlanConfig {
        grasps: a.grasps,
        time_limit,
        max_candidates: a.max_candidates,
        seed: a.seed,
        threads: a.threads,
        record_rejections: a.rejected.is_some(),
    };
    config.validate()?;
    let setup = planner::Setup::load(&hand, &object, options)?;
    if let Some(w) = setup.size_warning() {
        tell!("warning: {w}");
    }
    let built = std::time::Instant::now();
    let planner = setup.planner()?;
    let stages_built = built.elapsed();
    let result = planner.plan(&config)?;
    say!("{}", cli::plan::summary(&setup, stages_built, &result))?;
    let file = planner::PlanFile::new(&setup, &result, a.seed);
    if let Some(path) = &a.output {
        write(path, &(serde_json::to_string_pretty(&file)? + "\n"))?;
        sayln!("wrote {path}")?;
    }
    if let Some(path) = &a.rejected {
        let mut text = String::new();
        for r in planner::PlanFile::rejected(&result) {
            text += &serde_json::to_string(&r)?;
            text += "\n";
        }
        write(path, &text)?;
        sayln!("wrote {} rejected candidates to {path}", result.rejected.len())?;
    }
    if a.render.is_some() || a.gltf.is_some() {
        if result.grasps.is_empty() {
            return Err("nothing to render: no grasp was found".into());
        }
        let scene = planner::render::Scene::of_grasp(&setup, &result.grasps[0])?;
        if let Some(path) = &a.render {
            scene.write_png(std::path::Path::new(path), 960, 720)?;
            sayln!("wrote {path}")?;
        }
        if let Some(path) = &a.gltf {
            scene.write_gltf(std::path::Path::new(path))?;
            sayln!("wrote {path}")?;
        }
    }
    Ok(())
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.command {
        Command::Plan(a) => plan(&a),
        Command::Hand { command: HandCommand::Info { path, json } } => {
            let h = cli::LoadedHand::load(&path)?;
            let info = cli::HandInfo::new(&h);
            if json {
                sayln!("{}", serde_json::to_string_pretty(&info)?)?;
            } else {
                say!("{}", info.text())?;
            }
            Ok(())
        }
        Command::Hand { command: HandCommand::Sidecar { path } } => {
            let urdf = cli::urdf_path(&path)?;
            let model = hand_kinematics::HandModel::from_urdf_file(&urdf)?;
            // The sidecar goes next to the URDF, which it names by file name.
            let name = urdf.file_name().map_or_else(|| urdf.display().to_string(), |f| f.to_string_lossy().into());
            say!("{}", cli::draft_sidecar(&model, &name)?)?;
            Ok(())
        }
        Command::Hand { command: HandCommand::Fk { path, joints } } => {
            let h = cli::LoadedHand::load(&path)?;
            let q = cli::parse_joints(&h.model, &joints)?;
            if !h.model.within_limits(&q, 1e-9)? {
                tell!("warning: the joint values are outside the limits");
            }
            let poses = h.model.forward(&q)?;
            let rows: Vec<(String, usize, nalgebra::Vector3<f64>)> = match &h.hand {
                Some(hand) => hand.fingers.iter().map(|f| (f.spec.name.clone(), f.link, f.tip_point())).collect(),
                None => h
                    .model
                    .leaf_links()
                    .into_iter()
                    .map(|l| (h.model.links()[l].name.clone(), l, nalgebra::Vector3::zeros()))
                    .collect(),
            };
            for (name, link, p) in rows {
                let pose = poses[link];
                let x = pose * nalgebra::Point3::from(p);
                let r = pose.rotation.coords;
                sayln!(
                    "{{\"finger\":{:?},\"link\":{:?},\"point\":[{:.6},{:.6},{:.6}],\"rotation_xyzw\":[{:.6},{:.6},{:.6},{:.6}]}}",
                    name,
                    h.model.links()[link].name,
                    x.x,
                    x.y,
                    x.z,
                    r[0],
                    r[1],
                    r[2],
                    r[3]
                )?;
            }
            Ok(())
        }
        Command::Object { command: ObjectCommand::Info { file, object_options: o, json } } => {
            let idle = o.changed(false);
            if !idle.is_empty() {
                return Err(format!("{} set, but object info has no gravity term", idle.join(", ")).into());
            }
            let ctx = cli::ObjectContext::load(&file, &object_options(&o, false, None))?;
            let info = cli::ObjectInfo::new(&file, &ctx);
            if json {
                sayln!("{}", serde_json::to_string_pretty(&info)?)?;
            } else {
                say!("{}", info.text())?;
            }
            Ok(())
        }
        Command::Quality { input, method, edges, convention, tws, rel_tol, object, object_options: o, threads } => {
            let name = match method {
                MethodArg::Exact => "exact",
                MethodArg::L1 => "l1",
                MethodArg::Linf => "linf",
            };
            // The exact GWS has no edges: asking for them is a mistake, not a no-op.
            if name == "exact" && (edges.is_some() || convention.is_some()) {
                return Err("--edges and --convention apply to --method l1 and linf, not exact".into());
            }
            if threads > grasp::MAX_THREADS {
                return Err(format!("--threads {threads}: at most {}", grasp::MAX_THREADS).into());
            }
            let edges = edges.unwrap_or(8);
            let convention = match convention.unwrap_or(ConventionArg::UnitNorm) {
                ConventionArg::UnitNorm => EdgeConvention::UnitNorm,
                ConventionArg::UnitNormal => EdgeConvention::UnitNormal,
            };
            let options = cli::QualityOptions {
                method: cli::method(name, edges, convention).expect("known method"),
                tws: match tws {
                    TwsArg::Sphere => cli::Tws::Sphere,
                    TwsArg::Wrenches => cli::Tws::Wrenches,
                    TwsArg::Ows => cli::Tws::Ows,
                    TwsArg::OwsGravity => cli::Tws::OwsGravity,
                    TwsArg::OwsExact => cli::Tws::OwsExact,
                },
                config: QualityConfig { rel_tol, ..QualityConfig::default() },
                threads,
            };
            // Options that would change nothing are a mistake, not a no-op.
            let idle = match (&object, tws) {
                (None, _) => o.changed(true),
                (Some(_), TwsArg::OwsGravity) => Vec::new(),
                (Some(_), _) => o.changed(false),
            };
            if !idle.is_empty() {
                return Err(format!(
                    "{} set, but {}",
                    idle.join(", "),
                    if object.is_none() {
                        "there is no --object"
                    } else {
                        "only --tws ows+gravity uses the gravity options"
                    }
                )
                .into());
            }
            let file = cli::QualityInput::read(&input)?;
            let ctx = match &object {
                Some(path) => {
                    let gravity = matches!(tws, TwsArg::OwsGravity);
                    let ctx = cli::ObjectContext::load(path, &object_options(&o, gravity, file.reference))?;
                    if !ctx.report.is_closed_solid() {
                        tell!("warning: {path} is not a closed solid; r is its surface centroid ({:?})", ctx.report);
                    }
                    Some(ctx)
                }
                None => None,
            };
            // Lines go out as they are done, in the file's order; a closed pipe stops the run.
            let mut out = std::io::BufWriter::new(std::io::stdout().lock());
            cli::evaluate_each(&file, &options, ctx.as_ref(), &mut |line| {
                serde_json::to_writer(&mut out, &line).map_err(|e| cli::Error::Output(e.into()))?;
                writeln!(out).map_err(cli::Error::Output)
            })?;
            out.flush().map_err(cli::Error::Output)?;
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that closed the pipe (`grasp quality … | head`) has all it wanted.
        Err(e) if matches!(e.downcast_ref(), Some(cli::Error::Output(io)) if io.kind() == std::io::ErrorKind::BrokenPipe) => {
            ExitCode::SUCCESS
        }
        Err(e) => {
            tell!("error: {e}");
            ExitCode::from(2)
        }
    }
}
