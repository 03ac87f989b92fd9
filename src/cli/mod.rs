//! The `snell` command line (DESIGN.md "Command line"). Exit status: 0 success or pass,
//! 1 a check failed, 2 bad input or usage.

mod bench;
mod bench_error;
mod diff;
mod fixtures;
mod fixtures_check;
pub mod intersect;
mod npy;
mod plan;
mod provenance;
mod render;
mod validate;

use clap::{Parser, Subcommand};
use std::fmt;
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

/// A failure with its exit status.
#[derive(Debug)]
pub enum CliError {
    /// Bad input or usage: exit 2.
    Input(String),
    /// A check failed: exit 1.
    Failed(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Failed(m) => f.write_str(m),
        }
    }
}

impl From<crate::scene::SceneError> for CliError {
    fn from(e: crate::scene::SceneError) -> Self {
        CliError::Input(e.to_string())
    }
}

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

/// A progress bar on stderr (drawn only on a terminal), or a hidden one with `--quiet`.
pub fn progress_bar(len: u64, quiet: bool, what: &str) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}
