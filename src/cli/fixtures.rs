//! `snell fixtures generate|check` (the work is `snell_check::fixtures`).

use super::CliError;
use clap::{Args, Subcommand};
use snell_check::fixtures::{check::check, generate, pool, scenes};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct FixturesArgs {
    #[command(subcommand)]
    pub what: FixturesCmd,
    /// The fixtures directory (holding scenes/ and ref/).
    #[arg(long, default_value = "fixtures", global = true)]
    pub dir: PathBuf,
    /// Only scenes whose name contains this.
    #[arg(long, global = true)]
    pub only: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// No progress bars.
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum FixturesCmd {
    /// Render the references (high spp) and their provenance.
    Generate {
        /// Reference spp for every scene (a square), instead of the recorded or probed one.
        #[arg(long)]
        spp: Option<u32>,
    },
    /// Re-render each scene at low spp and diff it against its reference.
    Check {
        /// Check spp (a square) instead of the recorded one.
        #[arg(long)]
        spp: Option<u32>,
        /// Stale or missing references are reported but do not fail the check.
        #[arg(long)]
        allow_stale: bool,
        /// Write every row and full diff report to this JSON file.
        #[arg(long)]
        json: Option<PathBuf>,
    },
}

pub fn run(a: FixturesArgs) -> Result<(), CliError> {
    let list = scenes(&a.dir, a.only.as_deref())?;
    let pool = pool(a.threads)?;
    pool.install(|| match a.what {
        FixturesCmd::Generate { spp } => generate(&a.dir, &list, spp, a.quiet),
        FixturesCmd::Check {
            spp,
            allow_stale,
            ref json,
        } => check(&a.dir, &list, spp, allow_stale, json.as_deref(), a.quiet),
    })
}
