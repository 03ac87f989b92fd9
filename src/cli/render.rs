//! `snell render SCENE -o OUT.exr|OUT.png`.

use super::{CliError, progress_bar};
use clap::Args;
use snell_core::output::{Format, refuse_overwrite, render_to_file};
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
    #[arg(long, value_parser = super::spp_parser())]
    pub spp: Option<u32>,
    /// Sampler: regular, random or jittered (overrides the scene).
    #[arg(long, value_parser = parse_sampler)]
    pub sampler: Option<SamplerKind>,
    /// Random seed (overrides the scene).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores; at most 1024). The image is bit-identical for any
    /// count.
    #[arg(long, value_parser = super::threads_parser())]
    pub threads: Option<usize>,
    /// Add per-pixel variance-of-the-mean channels (EXR only).
    #[arg(long)]
    pub variance: bool,
    /// PNG exposure in stops (-64 to 64; PNG output only).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_stops)]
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

/// `--exposure`: a finite number of stops in [-64, 64] (2^±64 takes any radiance to black or
/// white; NaN would make every pixel black).
pub fn parse_stops(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v.abs() <= 64.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a number of stops in -64..=64")),
        Err(_) => Err(format!("\"{s}\" is not a number")),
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
    if a.exposure != 0.0 && format != Format::Png {
        return Err(CliError::Input(format!(
            "{}: --exposure applies to PNG previews only (an EXR stores linear radiance)",
            a.output.display()
        )));
    }
    refuse_overwrite(&[("SCENE", &a.scene)], &[("--output", &a.output)])
        .map_err(CliError::Input)?;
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
    let done = pool
        .install(|| {
            render_to_file(&scene, &a.output, format, a.variance, a.exposure, &|| {
                pb.inc(1)
            })
        })
        .map_err(CliError::Input)?;
    pb.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    // The rate is of the rendering alone (without encoding and writing the file), as a
    // renderer's own render call is timed; guarded against a zero time on a coarse clock.
    let rendering = done.rendering.as_secs_f64();
    let samples = s.width as f64 * s.height as f64 * s.spp as f64;
    println!(
        "wrote {} ({}x{}, {} spp {}, seed {}, {:.4} s; rendering {:.4} s, {:.2} M samples/s)",
        a.output.display(),
        s.width,
        s.height,
        s.spp,
        s.sampler.name(),
        s.seed,
        secs,
        rendering,
        samples / rendering.max(1e-9) / 1e6
    );
    let non_finite = done.non_finite;
    if non_finite > 0 {
        return Err(CliError::Failed(format!(
            "{non_finite} samples were NaN or infinite (dropped); this is a bug"
        )));
    }
    Ok(())
}
