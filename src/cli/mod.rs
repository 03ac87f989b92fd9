//! The `snell` command line (docs/cli.md). Exit status: 0 success or pass,
//! 1 a check failed, 2 bad input or usage.

mod bench;
mod conformance;
mod diff;
mod fixtures;
mod intersect;
mod merge;
mod plan;
mod render;
mod schema;
mod validate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "snell",
    version = VERSION,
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
    /// Benchmarks: `rays` (ray throughput of the BVH), `render` (render throughput) and `error`
    /// (error against run time per sampler and strategy).
    Bench(bench::BenchArgs),
    /// The validation suite: every estimator checked against exact answers (exit 1 on failure).
    Validate(validate::ValidateArgs),
    /// Compare a render against a reference: statistics, FLIP and idiff-style thresholds.
    Diff(diff::DiffArgs),
    /// Write (generate) or re-check (check) the reference renders in fixtures/.
    Fixtures(fixtures::FixturesArgs),
    /// Join shards (`validate --calibrate`, `fixtures check` or `conformance run|check`, `--shard I/N --json`) into one report.
    Merge(merge::MergeArgs),
    /// Batch ray queries against a mesh (.npy in and out), for cross-checks against Embree.
    Intersect(intersect::IntersectArgs),
    /// The oracle suite for any renderer: export scenes and exact images, check renders, run.
    Conformance(conformance::ConformanceArgs),
    /// Print the JSON Schema of the scene file (for editors: docs/scene-format.md#editors-and-the-json-schema).
    Schema,
}

pub use snell_check::Error as CliError;

/// Most worker threads a command starts: far above any machine's cores, far below the count
/// whose stack reservations exhaust memory (`--threads 100000` spent 11 s and 234 MB before
/// the OS refused).
pub const MAX_THREADS: u64 = 1024;

/// `--threads N`: 1..=[`MAX_THREADS`].
pub fn threads_parser() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..=MAX_THREADS)
}

/// `--spp N`: 1..=2^20 (`scene::build::MAX_SPP`), the range a scene accepts.
pub fn spp_parser() -> clap::builder::RangedU64ValueParser<u32> {
    clap::builder::RangedU64ValueParser::<u32>::new()
        .range(1..=snell_core::scene::build::MAX_SPP as u64)
}

/// A count that must be at least 1 (`--rays`, `--repeat`, `--width`).
pub fn positive_u32() -> clap::builder::RangedU64ValueParser<u32> {
    clap::builder::RangedU64ValueParser::<u32>::new().range(1..=u32::MAX as u64)
}

/// The git commit this binary was built from (build.rs), `unknown` outside a git checkout.
pub const GIT_COMMIT: &str = env!("SNELL_GIT_COMMIT");
/// `snell --version`: the version and the git commit.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("SNELL_GIT_COMMIT"),
    ")"
);

/// This process's provenance: version, commit, command line, threads, host.
pub(crate) fn provenance() -> snell_check::provenance::Provenance {
    snell_check::provenance::Provenance::of_this_process(env!("CARGO_PKG_VERSION"), GIT_COMMIT)
}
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
        Command::Merge(args) => merge::run(args),
        Command::Conformance(args) => conformance::run(args),
        Command::Schema => schema::run(),
    }
}
