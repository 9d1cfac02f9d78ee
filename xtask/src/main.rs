//! Project tasks: `cargo xtask` lists them.

// `print!` and `println!` panic when standard output is closed (`cargo xtask … | head`);
// these write the same text and end the process quietly there instead.
macro_rules! print {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = write!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e);
        }
    }};
}
macro_rules! println {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            $crate::stdout_failed(e);
        }
    }};
}

/// Ends the process after a failed write to standard output: quietly (status 0) when the
/// reader has gone, with the error (status 1) otherwise, e.g. a full disk.
fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    let _ = std::io::Write::write_fmt(
        &mut std::io::stderr(),
        format_args!("error: cannot write to standard output: {e}\n"),
    );
    std::process::exit(1);
}

use grasp::{Contact, Friction, Grasp, Quality, QualityEvaluator, TorqueReference};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use wrench::{EdgeConvention, Goal, Method, QualityConfig, SphereEvaluator};

const TASKS: &[(&str, &str)] = &[
    (
        "stats [--objects a,b] [--contacts 3,4,5] [--mu M] [--samples N] [--seed S] [--threads T] [--quick] [--shard i/N] [--resume] [--run NAME]",
        "the §6.5 studies (figs. 6.14, 6.15) into target/stats/<run>/",
    ),
    ("stats merge DIR... [--out DIR]", "merge sharded partial results exactly"),
    ("human [--check]", "write the human-like grasps objects/<name>.human.json (or check that they are current)"),
    (
        "ows-error [--grasps N] [--samples N] [--seed S]",
        "error of the OWS ellipsoid measure against the exact sampled OWS, and its change with r (docs/ows-ellipsoid.md)",
    ),
    (
        "bench-ows [--grasps N]",
        "time to build the OWS ellipsoid of a 16k-triangle mesh, and Q_BF(OWS) per grasp against the sphere case (docs/benchmarks.md)",
    ),
    (
        "bench-ik [--samples N]",
        "fingertip IK time per grasp on the bundled hands, from random starts (docs/benchmarks.md)",
    ),
    (
        "bench-plan [--seeds N] [--time-limit S] [--objects a,b|PATHS] [--hand NAME|PATH]",
        "the planner with the DLR Hand II on each bundled object: median time to the first and the 10th grasp, stage rejection rates (docs/benchmarks.md)",
    ),
    (
        "fc-heuristic [--grasps N]",
        "the planner's cone heuristic against the exact force-closure test on uniform grasps of each bundled object (docs/benchmarks.md)",
    ),
    ("primitives [--check]", "write the procedural test objects to objects/*.obj (or check that they are current)"),
    ("q2-error [--grasps N] [--seed S]", "error of Q1(m) and Q2(m) against the exact Q, m = 4…64 (docs/benchmarks.md)"),
    (
        "bench-quality [--grasps N] [--seed S] [--torsion G]",
        "per-grasp time of exact, L∞ and L1 quality, k = 3, 4, 5 (docs/benchmarks.md)",
    ),
    (
        "quality-anatomy [--grasps N] [--seed S]",
        "where the exact measure's work goes: facets created to each gap, the time per facet, and the work a perfect upper bound would save (docs/benchmarks.md)",
    ),
];

/// Sphere radius of the benchmark grasps, in m; also the torque length λ.
const RADIUS: f64 = 0.05;
const MU: f64 = 0.5;

fn usage() {
    eprintln!("usage: cargo xtask <task> [options]\n\ntasks:");
    for (name, what) in TASKS {
        eprintln!("  {name:42} {what}");
    }
}

fn option(args: &[String], name: &str, default: u64) -> Result<u64, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args.get(i + 1).and_then(|v| v.parse().ok()).ok_or(format!("{name} needs a whole number")),
    }
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("primitives") => primitives(&args[1..]),
        Some("stats") if args.get(1).map(String::as_str) == Some("merge") => stats_merge(&args[2..]),
        Some("stats") => stats(&args[1..]),
        Some("human") => human(&args[1..]),
        Some("ows-error") => ows_error(&args[1..]),
        Some("bench-ows") => bench_ows(&args[1..]),
        Some("bench-ik") => bench_ik(&args[1..]),
        Some("bench-plan") => bench_plan(&args[1..]),
        Some("fc-heuristic") => fc_heuristic(&args[1..]),
        Some("q2-error") => q2_error(&args[1..]),
        Some("bench-quality") => bench_quality(&args[1..]),
        Some("quality-anatomy") => quality_anatomy(&args[1..]),
        Some(other) => Err(format!("unknown task {other:?}")),
        None => {
            usage();
            return std::process::ExitCode::SUCCESS;
        }
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            usage();
            std::process::ExitCode::from(2)
        }
    }
}

/// `k` contacts uniform on the sphere, outward normals.
fn sphere_grasp(rng: &mut ChaCha8Rng, k: usize) -> Grasp {
    let contacts = (0..k)
        .map(|_| {
            loop {
                let v: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if n > 0.1 && n <= 1.0 {
                    let d = v.map(|x| x / n);
                    break Contact::new(d.map(|x| x * RADIUS), d).expect("finite");
                }
            }
        })
        .collect();
    Grasp::new(contacts).expect("non-empty")
}

fn evaluator(method: Method) -> SphereEvaluator {
    soft_evaluator(method, 0.0)
}

/// [`evaluator`] with soft fingers of torsional friction length `torsion` (m).
fn soft_evaluator(method: Method, torsion: f64) -> SphereEvaluator {
    let r = TorqueReference::new([0.0; 3], RADIUS).expect("valid");
    SphereEvaluator::new(Friction::soft(MU, torsion).expect("valid"), r, method).expect("valid")
}

fn fc_grasps(rng: &mut ChaCha8Rng, k: usize, n: usize, exact: &SphereEvaluator) -> Vec<(Grasp, f64)> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let g = sphere_grasp(rng, k);
        if let Quality::ForceClosure(b) = exact.quality(&g).quality {
            out.push((g, b.mid()));
        }
    }
    out
}

fn value(q: Quality) -> f64 {
    match q {
        Quality::ForceClosure(b) => b.mid(),
        _ => 0.0,
    }
}

fn quantile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn q2_error(args: &[String]) -> Result<(), String> {
    let n = option(args, "--grasps", 200)? as usize;
    let seed = option(args, "--seed", 1)?;
    println!(
        "Relative error (Q_exact − Q_m)/Q_exact over {n} random force-closure grasps per k on a sphere of radius {RADIUS} m, μ = {MU}, λ = {RADIUS} m, seed {seed}; the exact Q to rel. 1e-6."
    );
    println!("Negative errors mean the linearisation overestimates (unit normal component edges).\n");
    println!("| k | m | Q2 unit-norm: median | max | Q1 unit-norm: median | max | Q2 unit-normal: median | min |");
    println!("|---|---|---|---|---|---|---|---|");
    let exact = evaluator(Method::Exact).with_config(QualityConfig { rel_tol: 1e-6, ..QualityConfig::default() });
    for k in [3, 4, 5] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + k as u64);
        let grasps = fc_grasps(&mut rng, k, n, &exact);
        for m in [4, 8, 16, 32, 64] {
            let err = |method: Method| {
                let eval = evaluator(method);
                let mut e: Vec<f64> = grasps.iter().map(|(g, q)| (q - value(eval.quality(g).quality)) / q).collect();
                e.sort_by(f64::total_cmp);
                e
            };
            let q2 = err(Method::Linf { edges: m, convention: EdgeConvention::UnitNorm });
            let q1 = err(Method::L1 { edges: m, convention: EdgeConvention::UnitNorm });
            let q2n = err(Method::Linf { edges: m, convention: EdgeConvention::UnitNormal });
            println!(
                "| {k} | {m} | {:.2} % | {:.2} % | {:.1} % | {:.1} % | {:.2} % | {:.2} % |",
                100.0 * quantile(&q2, 0.5),
                100.0 * q2[q2.len() - 1],
                100.0 * quantile(&q1, 0.5),
                100.0 * q1[q1.len() - 1],
                100.0 * quantile(&q2n, 0.5),
                100.0 * q2n[0]
            );
        }
    }
    Ok(())
}

fn bench_quality(args: &[String]) -> Result<(), String> {
    let n = option(args, "--grasps", 1000)? as usize;
    let seed = option(args, "--seed", 1)?;
    // Soft fingers (m); two of them can be force closure, so k starts at 2.
    let torsion = match args.iter().position(|a| a == "--torsion") {
        None => 0.0,
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|g| g.is_finite() && *g >= 0.0)
            .ok_or("--torsion needs a length in m, at least 0")?,
    };
    let soft = if torsion > 0.0 { format!(", soft fingers γ = {torsion} m") } else { String::new() };
    println!(
        "Per-grasp wall time in µs over {n} random force-closure grasps per k on a sphere of radius {RADIUS} m, μ = {MU}, λ = {RADIUS} m{soft}, seed {seed}; one thread.\n"
    );
    println!("| method | k | median µs | p90 µs | mean iterations | mean facets |");
    println!("|---|---|---|---|---|---|");
    let exact = soft_evaluator(Method::Exact, torsion);
    let conv = EdgeConvention::UnitNorm;
    let ks: &[usize] = if torsion > 0.0 { &[2, 3, 4, 5] } else { &[3, 4, 5] };
    for &k in ks {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + k as u64);
        let grasps = fc_grasps(&mut rng, k, n, &exact);
        let runs = [
            ("exact, rel 1e-3", Method::Exact, Goal::Value, 1e-3),
            ("exact, rel 1e-2", Method::Exact, Goal::Value, 1e-2),
            ("exact, force closure only", Method::Exact, Goal::ForceClosure, 1e-3),
            ("L∞ m = 8", Method::Linf { edges: 8, convention: conv }, Goal::Value, 1e-3),
            ("L1 m = 8", Method::L1 { edges: 8, convention: conv }, Goal::Value, 1e-3),
        ];
        for (name, method, goal, rel_tol) in runs {
            let config = QualityConfig { goal, rel_tol, ..QualityConfig::default() };
            let eval = soft_evaluator(method, torsion).with_config(config);
            let mut times = Vec::with_capacity(n);
            let (mut iterations, mut facets) = (0usize, 0usize);
            for (g, _) in &grasps {
                let t = Instant::now();
                let r = eval.quality(g);
                times.push(t.elapsed().as_secs_f64() * 1e6);
                iterations += r.iterations;
                facets += r.n_facets;
            }
            times.sort_by(f64::total_cmp);
            println!(
                "| {name} | {k} | {:.0} | {:.0} | {:.1} | {:.0} |",
                quantile(&times, 0.5),
                quantile(&times, 0.9),
                iterations as f64 / n as f64,
                facets as f64 / n as f64
            );
        }
    }
    Ok(())
}

/// The exact measure's work on the benchmark grasps of [`bench_quality`] (the same
/// seeds): facets created until the certified gap first reaches 10⁻¹, 10⁻² and 10⁻³;
/// the facets created until the lower bound reaches (1 − 10⁻³)·Q, which is where a run
/// told Q by an oracle (a perfect upper bound from the start) could stop; and the wall
/// time per facet created, from timed runs at the default tolerance.
fn quality_anatomy(args: &[String]) -> Result<(), String> {
    let n = option(args, "--grasps", 300)? as usize;
    let seed = option(args, "--seed", 1)?;
    println!(
        "Means over {n} random force-closure grasps per k on a sphere of radius {RADIUS} m, μ = {MU}, λ = {RADIUS} m, seed {seed} (bench-quality's grasps); one thread.\n"
    );
    println!(
        "| k | facets to gap 1e-1 | to 1e-2 | to 1e-3 (the run) | to lower ≥ (1 − 1e-3)·Q | iterations, the run | iterations, oracle | ns per facet created |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let exact = evaluator(Method::Exact);
    let r = TorqueReference::new([0.0; 3], RADIUS).expect("valid");
    let friction = Friction::new(MU).expect("valid");
    for k in [3, 4, 5] {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + k as u64);
        let grasps = fc_grasps(&mut rng, k, n, &exact);
        let mut sums = [0.0f64; 6];
        let (mut seconds, mut facets) = (0.0, 0usize);
        let tight = QualityConfig { rel_tol: 1e-6, ..QualityConfig::default() };
        for (g, _) in &grasps {
            let gws = wrench::GraspWrenchSpace::new(g, friction, &r);
            let initial = gws.initial_wrenches();
            let mut steps = Vec::new();
            let report = wrench::ball_quality_traced(
                &gws,
                initial.clone(),
                &grasp::Wrench::zeros(),
                &tight,
                &mut |s: &wrench::Step| steps.push(*s),
            )
            .map_err(|e| e.to_string())?;
            let q = report.quality.bounds().upper;
            let first = |ok: &dyn Fn(&wrench::Step) -> bool| steps.iter().find(|s| ok(s)).or(steps.last()).copied();
            let at_gap = |tol: f64| first(&|s| s.lower > 0.0 && s.upper - s.lower <= tol * s.upper);
            let (run, oracle) = (at_gap(1e-3), first(&|s| s.lower >= (1.0 - 1e-3) * q));
            let (Some(g1), Some(g2), Some(run), Some(oracle)) = (at_gap(1e-1), at_gap(1e-2), run, oracle) else {
                return Err("a run without steps".into());
            };
            for (sum, x) in sums.iter_mut().zip([
                g1.created,
                g2.created,
                run.created,
                oracle.created,
                run.iteration,
                oracle.iteration,
            ]) {
                *sum += x as f64;
            }
            // The default run, timed; its work is the trace's up to its stopping step.
            let t = Instant::now();
            let timed = wrench::sphere_quality(&gws, initial, &QualityConfig::default()).map_err(|e| e.to_string())?;
            seconds += t.elapsed().as_secs_f64();
            if timed.iterations != run.iteration {
                return Err(format!(
                    "the default run took {} iterations, its trace {}",
                    timed.iterations, run.iteration
                ));
            }
            facets += run.created;
        }
        let m = sums.map(|x| x / n as f64);
        println!(
            "| {k} | {:.0} | {:.0} | {:.0} | {:.0} | {:.1} | {:.1} | {:.0} |",
            m[0],
            m[1],
            m[2],
            m[3],
            m[4],
            m[5],
            seconds * 1e9 / facets as f64
        );
    }
    Ok(())
}

/// The file a primitive is written to, relative to the workspace root.
fn primitive_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("objects").join(format!("{name}.obj"))
}

fn primitives(args: &[String]) -> Result<(), String> {
    let check = args.iter().any(|a| a == "--check");
    println!("| object | triangles | volume (mesh) m³ | rel. error | centre of mass error / size |");
    println!("|---|---|---|---|---|");
    for p in object::primitives::all() {
        let text = p.mesh.to_obj_string(&format!("{}\nwritten by `cargo xtask primitives`; units: m", p.description));
        let path = primitive_path(p.name);
        if check {
            let on_disk = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            if on_disk != text {
                return Err(format!("{} is not what `cargo xtask primitives` writes", path.display()));
            }
        } else {
            std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        let m = p.mesh.mass_properties();
        let a = p.analytic.expect("every primitive has analytic values");
        let v = m.volume.ok_or("primitive is not a closed solid")?;
        let (lo, hi) = p.mesh.bounding_box();
        println!(
            "| {} | {} | {:.6e} | {:.1e} | {:.1e} |",
            p.name,
            p.mesh.triangles().len(),
            v,
            (v - a.volume) / a.volume,
            (m.center_of_mass - a.center_of_mass).norm() / (hi - lo).norm()
        );
    }
    Ok(())
}

fn ows_error(args: &[String]) -> Result<(), String> {
    use ows_ellipsoid::{ObjectWrenchSpace, OwsConfig, OwsEllipsoid, SampledOws, ows_quality};
    let n_grasps = option(args, "--grasps", 12)? as usize;
    let samples = option(args, "--samples", 1000)? as usize;
    let seed = option(args, "--seed", 1)?;
    let friction = Friction::new(MU).expect("valid");
    let cfg = QualityConfig::default();
    println!(
        "Q_BF against the OWS ellipsoid (§6.4) and against the exact sampled OWS, {samples} surface samples per object, {n_grasps} random force-closure 4-contact grasps per object, μ = {MU}, r = centre of mass, seed {seed}."
    );
    println!(
        "Ratio is Q_ellipsoid / Q_exact (the ellipsoid encloses the OWS, so it is at most 1 up to the tolerances). r shift: the largest relative change of Q_ellipsoid when r moves by 10 % of the object's size along x, y or z (Q_exact does not change).\n"
    );
    println!(
        "| object | torque rank | ratio min | ratio median | ratio max | r shift median | r shift max | ms ellipsoid | ms exact |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for p in object::primitives::all() {
        let mesh = &p.mesh;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let base = OwsConfig { samples, ..OwsConfig::default() };
        let ows = ObjectWrenchSpace::sample(mesh, &base, &mut rng).map_err(|e| e.to_string())?;
        let ellipsoid = OwsEllipsoid::new(&ows, None).map_err(|e| e.to_string())?;
        let exact = SampledOws::new(&ows).map_err(|e| e.to_string())?;
        let com = mesh.mass_properties().center_of_mass;
        let (lo, hi) = mesh.bounding_box();
        let size = (hi - lo).norm();
        let shifted: Vec<OwsEllipsoid> = (0..3)
            .map(|axis| {
                let mut r = [com.x, com.y, com.z];
                r[axis] += 0.1 * size;
                let cfg = OwsConfig { reference: Some(r), torque_length: Some(ows.reference().length()), ..base };
                let o = ObjectWrenchSpace::sample(mesh, &cfg, &mut ChaCha8Rng::seed_from_u64(seed))
                    .expect("sampled once already");
                OwsEllipsoid::new(&o, None).expect("computed once already")
            })
            .collect();
        let sampler = object::SurfaceSampler::new(mesh).ok_or("no area")?;
        let (mut errors, mut shifts) = (Vec::new(), Vec::new());
        let (mut t_ell, mut t_exact) = (0.0, 0.0);
        let mut grng = ChaCha8Rng::seed_from_u64(seed + 100);
        let mut tries = 0;
        while errors.len() < n_grasps && tries < 100 * n_grasps {
            tries += 1;
            let contacts = sampler
                .samples(mesh, 4, &mut grng)
                .iter()
                .map(|s| {
                    Contact::new([s.point.x, s.point.y, s.point.z], [s.normal.x, s.normal.y, s.normal.z])
                        .expect("finite")
                })
                .collect();
            let grasp = Grasp::new(contacts).expect("non-empty");
            let t = Instant::now();
            let approx = ows_quality(&grasp, friction, &ellipsoid, &cfg).map_err(|e| e.to_string())?;
            let dt_ell = t.elapsed().as_secs_f64();
            let Quality::ForceClosure(a) = approx.quality else { continue };
            let t = Instant::now();
            let x = exact.quality(&grasp, friction, &cfg).map_err(|e| e.to_string())?.bounds;
            t_exact += t.elapsed().as_secs_f64();
            t_ell += dt_ell;
            errors.push(a.mid() / x.mid());
            let worst = shifted
                .iter()
                .map(|e| {
                    let q =
                        ows_quality(&grasp, friction, e, &cfg).map(|r| r.quality.bounds().mid()).unwrap_or(f64::NAN);
                    ((q - a.mid()) / a.mid()).abs()
                })
                .fold(0.0, f64::max);
            shifts.push(worst);
        }
        if errors.is_empty() {
            println!("| {} | {} | – | – | – | – | – | – | – |", p.name, ellipsoid.torque_ellipsoid().rank);
            continue;
        }
        errors.sort_by(f64::total_cmp);
        shifts.sort_by(f64::total_cmp);
        let n = errors.len() as f64;
        println!(
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.1} % | {:.1} % | {:.1} | {:.0} |",
            p.name,
            ellipsoid.torque_ellipsoid().rank,
            errors[0],
            quantile(&errors, 0.5),
            errors[errors.len() - 1],
            100.0 * quantile(&shifts, 0.5),
            100.0 * shifts[shifts.len() - 1],
            1e3 * t_ell / n,
            1e3 * t_exact / n
        );
    }
    Ok(())
}

fn bench_ows(args: &[String]) -> Result<(), String> {
    use ows_ellipsoid::{ObjectWrenchSpace, OwsConfig, OwsEllipsoid, ows_quality};
    let n = option(args, "--grasps", 500)? as usize;
    let friction = Friction::new(MU).expect("valid");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut meshes = vec![("objects/sphere.obj (bundled)".to_string(), root.join("objects/sphere.obj"))];
    let shared = root.join("../shared/data/objects/ycb_006_mustard_bottle.obj");
    if shared.exists() {
        meshes.push(("YCB mustard bottle (../shared/data)".to_string(), shared));
    }
    println!(
        "OWS ellipsoid build (5000 surface samples, Khachiyan tolerance 1e-5) and per-grasp Q_BF, {n} random force-closure 4-contact grasps, μ = {MU}, r = centre of mass; one thread.\n"
    );
    println!(
        "| mesh | triangles | sample OWS ms | ellipsoid ms | Q_BF(OWS) median µs | sphere median µs | Q_BF(OWS) FC-only median µs |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, path) in meshes {
        let mut mesh = object::Mesh::load(&path, object::LoadOptions::default()).map_err(|e| e.to_string())?;
        mesh.orient();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let t = Instant::now();
        let ows = ObjectWrenchSpace::sample(&mesh, &OwsConfig::default(), &mut rng).map_err(|e| e.to_string())?;
        let t_ows = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let e = OwsEllipsoid::new(&ows, None).map_err(|e| e.to_string())?;
        let t_ell = t.elapsed().as_secs_f64();
        let sphere = SphereEvaluator::new(friction, *ows.reference(), Method::Exact).expect("valid");
        let sampler = object::SurfaceSampler::new(&mesh).ok_or("no area")?;
        let (mut q_ows, mut q_sph, mut q_fc) = (Vec::new(), Vec::new(), Vec::new());
        let fc_only = QualityConfig { goal: Goal::ForceClosure, ..QualityConfig::default() };
        while q_ows.len() < n {
            let contacts = sampler
                .samples(&mesh, 4, &mut rng)
                .iter()
                .map(|s| Contact::new(s.point.into(), s.normal.into_inner().into()).expect("finite"))
                .collect();
            let g = Grasp::new(contacts).expect("non-empty");
            let t = Instant::now();
            let r = ows_quality(&g, friction, &e, &QualityConfig::default()).map_err(|e| e.to_string())?;
            let dt = t.elapsed().as_secs_f64() * 1e6;
            if !r.quality.is_force_closure() {
                continue;
            }
            q_ows.push(dt);
            let t = Instant::now();
            let _ = sphere.quality(&g);
            q_sph.push(t.elapsed().as_secs_f64() * 1e6);
            let t = Instant::now();
            let _ = ows_quality(&g, friction, &e, &fc_only);
            q_fc.push(t.elapsed().as_secs_f64() * 1e6);
        }
        for v in [&mut q_ows, &mut q_sph, &mut q_fc] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "| {name} | {} | {:.1} | {:.1} | {:.0} | {:.0} | {:.0} |",
            mesh.triangles().len(),
            1e3 * t_ows,
            1e3 * t_ell,
            quantile(&q_ows, 0.5),
            quantile(&q_sph, 0.5),
            quantile(&q_fc, 0.5)
        );
    }
    Ok(())
}

fn bench_ik(args: &[String]) -> Result<(), String> {
    use grasp::HandConfigurator;
    use hand_kinematics::{Hand, IkConfig, IkSolver};
    use nalgebra::{Isometry3, Vector3};
    let n = option(args, "--samples", 1000)? as usize;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../hands");
    println!(
        "Fingertip IK from random starts: random feasible configurations and palm poses, their fingertip contacts (pads facing in), solved with the finger assignment given (`solve_assigned`) and searched (`configure`); {n} samples per hand, one thread.\n"
    );
    println!(
        "| hand | fingers | DOF | solved | median µs (assigned) | p90 µs | median µs (configure) | worst residual mm |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for name in ["dlr_hand_ii", "barrett_bh8_like", "parallel_jaw"] {
        let hand = Hand::load(root.join(name)).map_err(|e| e.to_string())?;
        let solver = IkSolver::new(hand.clone(), IkConfig::default());
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut t_assigned, mut t_configure) = (Vec::new(), Vec::new());
        let (mut solved, mut worst) = (0, 0.0f64);
        for _ in 0..n {
            let q = hand.model.random_configuration(&mut rng);
            let palm = Isometry3::new(
                Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
                Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
            );
            let contacts = hand.pad_contacts(&q, &palm).map_err(|e| e.to_string())?;
            let assignment: Vec<usize> = (0..hand.fingers.len()).collect();
            let t = Instant::now();
            let r = solver.solve_assigned(&contacts, &assignment);
            t_assigned.push(t.elapsed().as_secs_f64() * 1e6);
            if let Ok(c) = r {
                solved += 1;
                worst = worst.max(c.position_residual);
            }
            let g = Grasp::new(contacts).expect("non-empty");
            let t = Instant::now();
            let _ = solver.configure(&g);
            t_configure.push(t.elapsed().as_secs_f64() * 1e6);
        }
        t_assigned.sort_by(f64::total_cmp);
        t_configure.sort_by(f64::total_cmp);
        println!(
            "| {name} | {} | {} | {solved} / {n} | {:.0} | {:.0} | {:.0} | {:.3} |",
            hand.fingers.len(),
            hand.model.n_dofs(),
            quantile(&t_assigned, 0.5),
            quantile(&t_assigned, 0.9),
            quantile(&t_configure, 0.5),
            worst * 1e3
        );
    }
    Ok(())
}

fn workspace_root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn text_option<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(String::as_str)
}

/// `cargo xtask stats`: the studies of §6.5.
fn stats(args: &[String]) -> Result<(), String> {
    let known = [
        "--objects",
        "--contacts",
        "--mu",
        "--samples",
        "--seed",
        "--threads",
        "--quick",
        "--shard",
        "--resume",
        "--run",
    ];
    let mut i = 0;
    while i < args.len() {
        if !known.contains(&args[i].as_str()) {
            return Err(format!("unknown option {:?}", args[i]));
        }
        i += if ["--quick", "--resume"].contains(&args[i].as_str()) { 1 } else { 2 };
    }
    let quick = args.iter().any(|a| a == "--quick");
    let mut config = if quick { stats::StudyConfig::quick() } else { stats::StudyConfig::full() };
    if let Some(o) = text_option(args, "--objects") {
        config.objects = o.split(',').map(str::to_string).collect();
    }
    if let Some(k) = text_option(args, "--contacts") {
        config.contacts = k
            .split(',')
            .map(|x| x.parse().map_err(|_| format!("--contacts: bad number {x:?}")))
            .collect::<Result<_, _>>()?;
    }
    if let Some(m) = text_option(args, "--mu") {
        config.mu = m.parse().map_err(|_| format!("--mu: bad number {m:?}"))?;
    }
    config.samples = option(args, "--samples", config.samples)?;
    config.seed = option(args, "--seed", config.seed)?;
    if let Some(sh) = text_option(args, "--shard") {
        let (a, b) = sh.split_once('/').ok_or(format!("--shard {sh:?}: use i/N"))?;
        config.shard =
            (a.parse().map_err(|_| format!("--shard {sh:?}"))?, b.parse().map_err(|_| format!("--shard {sh:?}"))?);
    }
    let threads = option(args, "--threads", 0)? as usize;
    let run = text_option(args, "--run").map(str::to_string).unwrap_or_else(|| {
        let base = if quick { "quick".to_string() } else { format!("seed{}-n{}", config.seed, config.samples) };
        if config.shard.1 > 1 { format!("{base}-shard{}of{}", config.shard.0, config.shard.1) } else { base }
    });
    let root = workspace_root();
    let options = stats::RunOptions {
        objects_dir: root.join("objects"),
        out: root.join("target/stats").join(run),
        threads,
        resume: args.iter().any(|a| a == "--resume"),
        progress: true,
    };
    let start = Instant::now();
    stats::run(&config, &options).map_err(|e| e.to_string())?;
    eprintln!("wrote {} in {:.1} s", options.out.display(), start.elapsed().as_secs_f64());
    print!("{}", std::fs::read_to_string(options.out.join("summary.md")).map_err(|e| e.to_string())?);
    Ok(())
}

/// `cargo xtask stats merge DIR... [--out DIR]`.
fn stats_merge(args: &[String]) -> Result<(), String> {
    let mut dirs = Vec::new();
    let mut out = None;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--out" {
            out = Some(std::path::PathBuf::from(args.get(i + 1).ok_or("--out needs a directory")?));
            i += 2;
        } else {
            dirs.push(std::path::PathBuf::from(&args[i]));
            i += 1;
        }
    }
    if dirs.is_empty() {
        return Err("stats merge needs the shard directories".into());
    }
    let out = out.unwrap_or_else(|| dirs[0].with_file_name("merged"));
    stats::merge_dirs(&dirs, &out).map_err(|e| e.to_string())?;
    eprintln!("merged {} shards into {}", dirs.len(), out.display());
    print!("{}", std::fs::read_to_string(out.join("summary.md")).map_err(|e| e.to_string())?);
    Ok(())
}

/// `cargo xtask human`: the human-like grasps of the bundled objects.
fn human(args: &[String]) -> Result<(), String> {
    let check = args.iter().any(|a| a == "--check");
    let dir = workspace_root().join("objects");
    for (name, grasp_type, taxonomy, specs) in stats::human::bundled_specs() {
        let mesh =
            object::Mesh::load(dir.join(format!("{name}.obj")), Default::default()).map_err(|e| e.to_string())?;
        let contacts = specs
            .iter()
            .map(|&(finger, azimuth, z, why)| {
                let (point, normal) = stats::human::place(&mesh, azimuth, z)
                    .ok_or(format!("{name}: the ray at {azimuth}°, z = {z} m misses"))?;
                let round = |v: [f64; 3]| v.map(|x| (x * 1e9).round() / 1e9);
                Ok(stats::HumanContact {
                    point: round(point),
                    normal: round(normal),
                    finger: finger.into(),
                    why: why.into(),
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let text = stats::HumanGrasp::new(name, grasp_type, taxonomy, MU, contacts).to_json();
        let path = dir.join(format!("{name}.human.json"));
        if check {
            let old = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            if old != text {
                return Err(format!("{} is out of date: run cargo xtask human", path.display()));
            }
        } else {
            std::fs::write(&path, text).map_err(|e| e.to_string())?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// The median of durations where `None` is "not reached": `None` when half or more were not.
fn censored_median(values: &[Option<f64>]) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().map(|x| x.unwrap_or(f64::INFINITY)).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let m = if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) };
    m.is_finite().then_some(m)
}

fn bench_plan(args: &[String]) -> Result<(), String> {
    use planner::{PlanConfig, STAGE_NAMES, Setup, SetupOptions};
    let seeds = option(args, "--seeds", 20)?;
    let limit = option(args, "--time-limit", 8)?;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let hand = match args.iter().position(|a| a == "--hand") {
        Some(i) => args.get(i + 1).ok_or("--hand needs a folder name under hands/ or a hand folder")?.clone(),
        None => "dlr_hand_ii".to_string(),
    };
    // A bundled hand by name, or any hand folder (or sidecar) by path.
    let hand_path = match root.join("hands").join(&hand) {
        p if p.is_dir() => p,
        _ => std::path::PathBuf::from(&hand),
    };
    let all = ["glass", "bottle", "cylinder", "cube", "sphere", "cone", "cone2", "torus", "mug"];
    let objects: Vec<String> = match args.iter().position(|a| a == "--objects") {
        Some(i) => args.get(i + 1).ok_or("--objects needs a list")?.split(',').map(str::to_string).collect(),
        None => all.iter().map(|s| s.to_string()).collect(),
    };
    println!(
        "`grasp plan` defaults (hand-driven contacts, Q_BF(OWS) > 0, edges 5 mm, IK, collision), {}, seeds 1–{seeds}, \
         10 grasps or {limit} s per run, all cores. Times are wall clock from the start of planning (setup not included); \
         a median is `> {limit} s` when half the runs or more did not get there. Rejection rates are over all runs' candidates.\n",
        hand_path.display()
    );
    print!("| object | setup ms | first grasp, median ms | 10 grasps, median s | runs with ≥ 1 / 10 grasps |");
    for s in STAGE_NAMES {
        print!(" {s} |");
    }
    println!(" IK µs per try |");
    println!("|---|---|---|---|---|{}", "---|".repeat(STAGE_NAMES.len() + 1));
    for object_arg in &objects {
        // A bundled object by name, or any mesh by path (labelled by its file stem); an
        // open mesh is planned with the sphere TWS, since the OWS needs a closed volume.
        let object = match root.join(format!("objects/{object_arg}.obj")) {
            p if p.is_file() => p,
            _ => std::path::PathBuf::from(object_arg),
        };
        let name = object.file_stem().map_or_else(|| object_arg.clone(), |s| s.to_string_lossy().into_owned());
        let setup = match Setup::load(&hand_path, &object, SetupOptions::default()) {
            Err(planner::Error::NotClosed { .. }) => {
                eprintln!("{name}: not a closed solid; planning with the sphere TWS");
                Setup::load(
                    &hand_path,
                    &object,
                    SetupOptions { tws: planner::TaskSpace::Sphere, ..SetupOptions::default() },
                )
            }
            other => other,
        }
        .map_err(|e| e.to_string())?;
        let planner = setup.planner().map_err(|e| e.to_string())?;
        let (mut first, mut tenth) = (Vec::new(), Vec::new());
        let mut tried = vec![0u64; STAGE_NAMES.len()];
        let mut passed = vec![0u64; STAGE_NAMES.len()];
        let mut seconds = vec![0f64; STAGE_NAMES.len()];
        for seed in 1..=seeds {
            let config = PlanConfig {
                grasps: 10,
                time_limit: std::time::Duration::from_secs(limit),
                seed,
                ..PlanConfig::default()
            };
            let plan = planner.plan(&config).map_err(|e| e.to_string())?;
            first.push(plan.time_to_first.map(|d| d.as_secs_f64()));
            tenth.push(plan.time_to_each.get(9).map(|d| d.as_secs_f64()));
            for (k, s) in plan.stages.iter().take(STAGE_NAMES.len()).enumerate() {
                tried[k] += s.tried;
                passed[k] += s.passed;
                seconds[k] += s.seconds;
            }
            eprintln!(
                "{name} seed {seed}: {} grasps, {} candidates, first {:?}",
                plan.grasps.len(),
                plan.candidates,
                plan.time_to_first
            );
        }
        let ms = |v: Option<f64>| v.map_or(format!("> {}", limit * 1000), |x| format!("{:.0}", x * 1e3));
        let s = |v: Option<f64>| v.map_or(format!("> {limit}"), |x| format!("{x:.2}"));
        print!(
            "| {name} | {:.0} | {} | {} | {} / {} |",
            setup.elapsed.as_secs_f64() * 1e3,
            ms(censored_median(&first)),
            s(censored_median(&tenth)),
            first.iter().filter(|x| x.is_some()).count(),
            tenth.iter().filter(|x| x.is_some()).count()
        );
        for k in 0..STAGE_NAMES.len() {
            if tried[k] == 0 {
                print!(" – |");
            } else {
                print!(" {:.1} % |", 100.0 * (tried[k] - passed[k]) as f64 / tried[k] as f64);
            }
        }
        let ik = STAGE_NAMES.iter().position(|s| *s == "ik").expect("an IK stage");
        println!(" {:.0} |", 1e6 * seconds[ik] / tried[ik].max(1) as f64);
    }
    Ok(())
}

fn fc_heuristic(args: &[String]) -> Result<(), String> {
    use grasp::{ContactGenerator, GraspFilter};
    use planner::stages::{ConeHeuristic, SurfaceContacts};
    let n = option(args, "--grasps", 10_000)?;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let friction = Friction::new(MU).map_err(|e| e.to_string())?;
    println!(
        "The cone heuristic (stage 3) against the exact test (`Goal::ForceClosure`, torques about the centre of mass, λ = the largest vertex distance) on {n} uniform grasps per object and k, μ = {MU}.\n"
    );
    println!(
        "| object | k | rejected by the heuristic | of those force closure (wrong) | passed, not force closure | µs per test |"
    );
    println!("|---|---|---|---|---|---|");
    for name in ["glass", "bottle", "cylinder", "cube", "sphere", "cone", "cone2", "torus", "mug"] {
        let (mesh, _) =
            planner::load_object(&root.join(format!("objects/{name}.obj")), 1.0).map_err(|e| e.to_string())?;
        let c = mesh.mass_properties().center_of_mass;
        let length = mesh.vertices().iter().map(|v| (v - c).norm()).fold(0.0, f64::max);
        let reference = TorqueReference::new([c.x, c.y, c.z], length).map_err(|e| e.to_string())?;
        let exact = SphereEvaluator::new(friction, reference, Method::Exact)
            .map_err(|e| e.to_string())?
            .with_config(QualityConfig { goal: Goal::ForceClosure, ..QualityConfig::default() });
        let mesh = std::sync::Arc::new(mesh);
        for k in [3, 4] {
            let generator = SurfaceContacts::new(mesh.clone(), k).ok_or("no area")?;
            let heuristic = ConeHeuristic { friction };
            let (mut rejected, mut wrong, mut leaked, mut micros) = (0u64, 0u64, 0u64, 0.0);
            for i in 0..n {
                let g = generator.generate(planner::candidate_seed(7, i)).map_err(|e| e.to_string())?.grasp;
                let t = Instant::now();
                let verdict = heuristic.test(&g);
                micros += t.elapsed().as_secs_f64() * 1e6;
                let fc = matches!(exact.quality(&g).quality, Quality::ForceClosure(_));
                match (verdict.is_err(), fc) {
                    (true, true) => {
                        rejected += 1;
                        wrong += 1;
                    }
                    (true, false) => rejected += 1,
                    (false, false) => leaked += 1,
                    (false, true) => {}
                }
            }
            println!(
                "| {name} | {k} | {:.1} % | {wrong} | {:.1} % | {:.2} |",
                100.0 * rejected as f64 / n as f64,
                100.0 * leaked as f64 / n as f64,
                micros / n as f64
            );
        }
    }
    Ok(())
}
