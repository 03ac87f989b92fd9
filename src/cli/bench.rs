//! `snell bench rays|error` (the work is `snell_check::bench`).

use super::CliError;
use clap::{Args, Subcommand};
use snell_check::bench::{error, rays::rays_bench};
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
    /// Mrays/s of nearest-hit and any-hit queries on one thread.
    Rays {
        /// Mesh to trace (OBJ).
        #[arg(long, default_value = "fixtures/meshes/icosphere.obj")]
        mesh: PathBuf,
        /// Rays per kind (coherent rays come as a square grid of about this many).
        #[arg(long, default_value_t = 1 << 20, value_parser = super::positive_u32())]
        rays: u32,
        /// Repetitions; the best is reported (the least disturbed by other load).
        #[arg(long, default_value_t = 3, value_parser = super::positive_u32())]
        repeat: u32,
    },
}

pub fn run(a: BenchArgs) -> Result<(), CliError> {
    match a.what {
        BenchKind::Rays { mesh, rays, repeat } => rays_bench(&mesh, rays, repeat),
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
