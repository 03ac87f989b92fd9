//! `snell fixtures generate|check` (the work is `snell_check::fixtures`).

use super::CliError;
use clap::{Args, Subcommand};
use snell_check::fixtures::{check::check, generate, pool, scenes};
use snell_core::output::refuse_overwrite;
use std::path::{Path, PathBuf};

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
    /// Worker threads (default: all cores; at most 1024).
    #[arg(long, global = true, value_parser = super::threads_parser())]
    pub threads: Option<usize>,
    /// No progress bars.
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum FixturesCmd {
    /// Render the references (high spp) and their provenance.
    Generate {
        /// Reference spp for every scene (a square, at least 256), instead of the recorded or
        /// probed one.
        #[arg(long, value_parser = super::spp_parser())]
        spp: Option<u32>,
    },
    /// Re-render each scene at low spp and diff it against its reference.
    Check {
        /// Check spp (a square, at least 16) instead of the recorded one.
        #[arg(long, value_parser = super::spp_parser())]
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
    if let FixturesCmd::Check {
        json: Some(json), ..
    } = &a.what
    {
        // The report must not replace a scene, a reference or its provenance.
        let inputs: Vec<PathBuf> = list
            .iter()
            .flat_map(|(name, scene)| {
                let r = a.dir.join("ref");
                [
                    scene.clone(),
                    r.join(format!("{name}.exr")),
                    r.join(format!("{name}.json")),
                ]
            })
            .collect();
        let tagged: Vec<(&str, &Path)> = inputs.iter().map(|p| ("fixture", p.as_path())).collect();
        refuse_overwrite(&tagged, &[("--json", json)]).map_err(CliError::Input)?;
    }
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
