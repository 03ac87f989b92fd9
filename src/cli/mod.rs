//! The `snell` command line (docs/cli.md). Exit status: 0 success or pass,
//! 1 a check failed, 2 bad input or usage.

mod bench;
mod diff;
mod fixtures;
mod intersect;
mod plan;
mod render;
mod validate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "snell",
    version,
    about = "A validated ray tracer for FCG chapter 13, and a test-oracle toolkit"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to EXR (linear) or PNG (preview).
    Render(render::RenderArgs),
    /// Print what a scene contains, what the render needs and what it will skip.
    Plan {
        /// Scene file (JSON).
        scene: PathBuf,
    },
    /// Benchmarks: ray throughput of the BVH.
    Bench(bench::BenchArgs),
    /// The validation suite: every estimator checked against exact answers (exit 1 on failure).
    Validate(validate::ValidateArgs),
    /// Compare a render against a reference: statistics, FLIP and idiff-style thresholds.
    Diff(diff::DiffArgs),
    /// Write (generate) or re-check (check) the reference renders in fixtures/.
    Fixtures(fixtures::FixturesArgs),
    /// Batch ray queries against a mesh (.npy in and out), for cross-checks against Embree.
    Intersect(intersect::IntersectArgs),
}

pub use snell_check::Error as CliError;
pub(crate) use snell_check::progress::progress_bar;

/// Parse the process arguments and run. Usage errors exit 2 (clap's own convention).
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Failed(m)) => {
            eprintln!("snell: {m}");
            ExitCode::from(1)
        }
        Err(CliError::Input(m)) => {
            eprintln!("snell: error: {m}");
            ExitCode::from(2)
        }
    }
}

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Render(args) => render::run(args),
        Command::Plan { scene } => plan::run(&scene),
        Command::Bench(args) => bench::run(args),
        Command::Validate(args) => validate::run_cmd(args),
        Command::Diff(args) => diff::run(args),
        Command::Fixtures(args) => fixtures::run(args),
        Command::Intersect(args) => intersect::run(args),
    }
}
