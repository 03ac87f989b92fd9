//! `snell fixtures generate|check` (the work is `snell_check::fixtures`).

use super::CliError;
use clap::{Args, Subcommand};
use snell_check::fixtures::check::{CheckArgs, check};
use snell_check::fixtures::{generate, pool, scenes};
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
    /// Only shard I of N of the scenes (every N-th, by name): split a fixture set over machines.
    #[arg(long, global = true, value_parser = snell_check::shard::Shard::parse)]
    pub shard: Option<snell_check::shard::Shard>,
    /// No progress bars.
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum FixturesCmd {
    /// Render the references (exact, or many replicas) and their provenance.
    Generate {
        /// Samples per pixel of every statistical reference in all (at least 256; rounded up
        /// to whole replicas of the scene's spp), instead of the recorded or probed count.
        #[arg(long, value_parser = super::spp_parser())]
        spp: Option<u32>,
    },
    /// Re-render each scene with its own settings and compare it with its reference.
    Check {
        /// Re-render statistical fixtures with a jittered or random sampler at this spp
        /// instead of their own (a multiple of the reference's batch, at least 4 batches).
        #[arg(long, value_parser = super::spp_parser())]
        spp: Option<u32>,
        /// Stale or missing references are reported but do not fail the check.
        #[arg(long)]
        allow_stale: bool,
        /// Write every row and full diff report to this JSON file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write a JUnit XML report (one testcase per scene) for CI systems.
        #[arg(long)]
        junit: Option<PathBuf>,
    },
}

pub fn run(a: FixturesArgs) -> Result<(), CliError> {
    let list = scenes(&a.dir, a.only.as_deref()).map_err(|e| match e {
        CliError::Input(m) if !a.dir.join("scenes").is_dir() => CliError::Input(format!(
            "{m}\n  (no fixtures here: run from the repository root or point at them with --dir PATH/fixtures)"
        )),
        e => e,
    })?;
    let all: Vec<String> = list.iter().map(|(n, _)| n.clone()).collect();
    let list = match a.shard {
        Some(s) => s.slice(list),
        None => list,
    };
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
        FixturesCmd::Generate { spp } => {
            let mut prov = super::provenance();
            prov.only = a.only.clone();
            prov.shard = a.shard.map(|s| s.to_string());
            generate(&a.dir, &list, spp, &prov, a.quiet)
        }
        FixturesCmd::Check {
            spp,
            allow_stale,
            ref json,
            ref junit,
        } => {
            let mut prov = super::provenance();
            prov.only = a.only.clone();
            prov.shard = a.shard.map(|s| s.to_string());
            check(CheckArgs {
                dir: &a.dir,
                list: &list,
                scenes: all.clone(),
                shard: a.shard,
                spp,
                allow_stale,
                json: json.as_deref(),
                junit: junit.as_deref(),
                run: &prov,
                quiet: a.quiet,
            })
        }
    })
}
