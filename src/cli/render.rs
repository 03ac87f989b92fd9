//! `snell render SCENE -o OUT.exr|OUT.png`.

use super::{CliError, progress_bar};
use clap::Args;
use snell_core::output::{Format, write_film};
use snell_core::render::render;
use snell_core::scene::format::SamplerKind;
use snell_core::scene::{Scene, load_with_overrides};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// Output file: .exr (linear f32) or .png (sRGB preview).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Samples per pixel (overrides the scene; a square for regular and jittered).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Sampler: regular, random or jittered (overrides the scene).
    #[arg(long, value_parser = parse_sampler)]
    pub sampler: Option<SamplerKind>,
    /// Random seed (overrides the scene).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). The image is bit-identical for any count.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Add per-pixel variance-of-the-mean channels (EXR only).
    #[arg(long)]
    pub variance: bool,
    /// PNG exposure in stops.
    #[arg(long, default_value_t = 0.0)]
    pub exposure: f32,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn parse_sampler(s: &str) -> Result<SamplerKind, String> {
    match s {
        "regular" => Ok(SamplerKind::Regular),
        "random" => Ok(SamplerKind::Random),
        "jittered" => Ok(SamplerKind::Jittered),
        _ => Err(format!(
            "unknown sampler \"{s}\" (expected regular, random or jittered)"
        )),
    }
}

/// Load, validate and build a scene with command-line overrides applied.
pub fn load(
    path: &std::path::Path,
    spp: Option<u32>,
    sampler: Option<SamplerKind>,
    seed: Option<u64>,
) -> Result<Scene, CliError> {
    load_with_overrides(path, spp, sampler, seed).map_err(CliError::Input)
}

pub fn run(a: RenderArgs) -> Result<(), CliError> {
    let format = Format::from_path(&a.output).ok_or_else(|| {
        CliError::Input(format!(
            "{}: output must end in .exr or .png",
            a.output.display()
        ))
    })?;
    if a.variance && format != Format::Exr {
        return Err(CliError::Input("--variance needs an .exr output".into()));
    }
    if a.threads == Some(0) {
        return Err(CliError::Input("--threads must be at least 1".into()));
    }
    let scene = load(&a.scene, a.spp, a.sampler, a.seed)?;
    let s = scene.settings;
    if a.variance && s.spp < 2 {
        return Err(CliError::Input(
            "--variance needs at least 2 samples per pixel".into(),
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Input(format!("cannot start threads: {e}")))?;
    let pb = progress_bar(s.height as u64, a.quiet, "render");
    let start = Instant::now();
    let film = pool.install(|| render(&scene, &|| pb.inc(1)));
    pb.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    write_film(&a.output, &film, a.variance, a.exposure)
        .map_err(|e| CliError::Input(format!("cannot write {}: {e}", a.output.display())))?;
    println!(
        "wrote {} ({}x{}, {} spp {}, seed {}, {:.2} s, {:.2} M samples/s)",
        a.output.display(),
        s.width,
        s.height,
        s.spp,
        s.sampler.name(),
        s.seed,
        secs,
        (s.width as f64 * s.height as f64 * s.spp as f64) / secs / 1e6
    );
    if film.non_finite > 0 {
        return Err(CliError::Failed(format!(
            "{} samples were NaN or infinite (dropped); this is a bug",
            film.non_finite
        )));
    }
    Ok(())
}
