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
        /// Friction cone edges for l1 and linf.
        #[arg(long, default_value_t = 8)]
        edges: usize,
        /// How linearised cone edges are scaled.
        #[arg(long, value_enum, default_value = "unit-norm")]
        convention: ConventionArg,
        /// The task wrench space.
        #[arg(long, value_enum, default_value = "sphere")]
        tws: TwsArg,
        /// Relative tolerance of the exact algorithm's bounds.
        #[arg(long, default_value_t = wrench::quality::DEFAULT_REL_TOL)]
        rel_tol: f64,
    },
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    match args.command {
        Command::Quality { input, method, edges, convention, tws, rel_tol } => {
            if !(rel_tol.is_finite() && rel_tol > 0.0) {
                return Err(format!("--rel-tol must be positive, got {rel_tol}").into());
            }
            let convention = match convention {
                ConventionArg::UnitNorm => EdgeConvention::UnitNorm,
                ConventionArg::UnitNormal => EdgeConvention::UnitNormal,
            };
            let name = match method {
                MethodArg::Exact => "exact",
                MethodArg::L1 => "l1",
                MethodArg::Linf => "linf",
            };
            let options = cli::QualityOptions {
                method: cli::method(name, edges, convention).expect("known method"),
                tws: match tws {
                    TwsArg::Sphere => cli::Tws::Sphere,
                    TwsArg::Wrenches => cli::Tws::Wrenches,
                },
                config: QualityConfig { rel_tol, ..QualityConfig::default() },
            };
            let file = cli::QualityInput::read(&input)?;
            let lines = cli::evaluate(&file, &options)?;
            let mut out = std::io::stdout().lock();
            for line in lines {
                writeln!(out, "{}", serde_json::to_string(&line)?)?;
            }
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
