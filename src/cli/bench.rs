//! `snell bench rays|render|error` (the work is `snell_check::bench`).

use super::CliError;
use clap::{Args, Subcommand, ValueEnum};
use snell_check::bench::meshes::{MeshSet, MeshSource};
use snell_check::bench::{error, rays, render};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchKind,
}

#[derive(Debug, Subcommand)]
pub enum BenchKind {
    /// Run time against error for each sampler and strategy (CSV and SVG plot).
    Error(ErrorArgs),
    /// Mrays/s of nearest-hit and any-hit queries on one thread, best and worst of a few runs.
    Rays(RaysArgs),
    /// Msamples/s of the race scenes and the fixtures, on one thread and on all.
    Render(RenderArgs),
}

#[derive(Debug, Args)]
pub struct RaysArgs {
    /// Mesh to trace (OBJ); without it (or --set), the fixture icosphere.
    #[arg(long, conflicts_with = "set")]
    pub mesh: Option<PathBuf>,
    /// Meshes to trace: `default` the fixture icosphere; `full` also an icosphere of level 8
    /// and 32 stacked sheets, generated (the meshes of tools/embree_crosscheck.py --full).
    #[arg(long, value_enum)]
    pub set: Option<SetArg>,
    /// Rays per kind (coherent rays come as a square grid of about this many).
    #[arg(long, default_value_t = 1 << 20, value_parser = super::positive_u32())]
    pub rays: u32,
    /// Repetitions; the best is reported (the least disturbed by other load), the worst beside.
    #[arg(long, default_value_t = 3, value_parser = super::positive_u32())]
    pub repeat: u32,
    /// Also write the table as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// No progress lines on stderr.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The mesh sets of `snell bench rays --set`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SetArg {
    /// The fixture icosphere alone.
    Default,
    /// The fixture icosphere, an icosphere of level 8, 32 sheets.
    Full,
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene files (default: benchmarks/scenes/race_*.json, then fixtures/scenes/*.json).
    #[arg(long = "scene")]
    pub scenes: Vec<PathBuf>,
    /// Samples per pixel for every scene (default: each scene's own).
    #[arg(long, value_parser = super::spp_parser())]
    pub spp: Option<u32>,
    /// Runs per scene and thread count; the fastest is reported, the slowest beside it.
    #[arg(long, default_value_t = 3, value_parser = super::positive_u32())]
    pub repeat: u32,
    /// Thread counts to measure, e.g. `--threads 1,2` (default: 1 and all cores).
    #[arg(long, value_delimiter = ',', value_parser = super::threads_parser())]
    pub threads: Vec<usize>,
    /// Also write the table as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn run(a: BenchArgs) -> Result<(), CliError> {
    match a.what {
        BenchKind::Rays(a) => rays::run(rays::RaysOptions {
            meshes: match (a.mesh, a.set) {
                (Some(path), _) => MeshSource::Obj(path),
                (None, set) => MeshSource::Set(match set.unwrap_or(SetArg::Default) {
                    SetArg::Default => MeshSet::Default,
                    SetArg::Full => MeshSet::Full,
                }),
            },
            rays: a.rays,
            repeat: a.repeat,
            json: a.json,
            quiet: a.quiet,
        })
        .map(|_| ()),
        BenchKind::Render(a) => {
            let threads = if a.threads.is_empty() {
                let all = std::thread::available_parallelism().map_or(1, |n| n.get());
                if all > 1 { vec![1, all] } else { vec![1] }
            } else {
                a.threads
            };
            render::run(render::RenderBenchOptions {
                scenes: a.scenes,
                spp: a.spp,
                repeat: a.repeat,
                threads,
                json: a.json,
                quiet: a.quiet,
            })
            .map(|_| ())
        }
        BenchKind::Error(a) => error::run(error::ErrorOptions {
            out: a.out,
            width: a.width,
            ref_spp: a.ref_spp,
            max_spp: a.max_spp,
            quiet: a.quiet,
        }),
    }
}

#[derive(Debug, Args)]
pub struct ErrorArgs {
    /// Directory for error.csv and error.svg (benchmarks/ holds the committed figures).
    #[arg(long, default_value = error::DEFAULT_OUT)]
    pub out: PathBuf,
    /// Image width (height follows the scene's aspect ratio).
    #[arg(long, default_value_t = 64, value_parser = super::positive_u32())]
    pub width: u32,
    /// Samples per pixel of the reference (16× the sweep's largest, so its noise, which is
    /// subtracted, stays well below the errors measured).
    #[arg(long, default_value_t = 4096, value_parser = super::spp_parser())]
    pub ref_spp: u32,
    /// Largest spp of the sweep (1, 4, 16, … up to this).
    #[arg(long, default_value_t = 256, value_parser = super::spp_parser())]
    pub max_spp: u32,
    #[arg(short, long)]
    pub quiet: bool,
}
