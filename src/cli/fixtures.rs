//! `snell fixtures generate|check`: reference renders of every scene in `fixtures/scenes/`.
//!
//! - `generate` renders each scene with the jittered sampler at high spp (kept from the
//!   existing provenance; for a new scene, the largest square in [`MIN_REF_SPP`,
//!   `MAX_REF_SPP`] that a 16-spp probe predicts to fit [`REF_BUDGET_S`]), and writes
//!   `ref/NAME.exr` (R, G, B + variance.R/G/B) and `ref/NAME.json` (provenance).
//!   Jittered sampling is forced whatever the scene says: only a randomised sampler is an
//!   unbiased estimator with an honest per-pixel variance, which the statistical check needs.
//! - `check` renders each scene at `check_spp` with a different seed than the reference's,
//!   diffs it statistically against the reference (FLIP at the pinned exposure range beside),
//!   and prints a table. Exit 1 if any scene FAILs, or if any reference is STALE (the scene or
//!   a mesh it names changed since `generate`) or MISSING — a CI run must not pass on
//!   references that no longer describe the scenes; `--allow-stale` turns those into notes.
//!   Exit 2 if a scene cannot be loaded.

use super::diff::write_json;
use super::provenance::{Provenance, hashes, utc_now};
use super::render::load;
use super::{CliError, progress_bar};
use crate::diff::{DiffImage, DiffOptions, DiffReport, ExposureRange, VerdictMode, diff};
use crate::output::{ExrImage, write_exr};
use crate::render::{Film, render};
use crate::scene::desc::SamplerKind;
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Reference spp bounds (squares, for the jittered sampler).
pub const MIN_REF_SPP: u32 = 256;
pub const MAX_REF_SPP: u32 = 1024;
/// Time a new scene's reference render may take on this machine (seconds).
pub const REF_BUDGET_S: f64 = 20.0;
/// Samples per pixel of `fixtures check` (16× fewer than a 1024-spp reference, so the
/// reference's own noise is a small part of each z-score's variance).
pub const CHECK_SPP: u32 = 64;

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

/// Scene files in `dir/scenes`, sorted by name, filtered by `only`.
pub fn scenes(dir: &Path, only: Option<&str>) -> Result<Vec<(String, PathBuf)>, CliError> {
    let sdir = dir.join("scenes");
    let rd = std::fs::read_dir(&sdir)
        .map_err(|e| CliError::Input(format!("{}: {e}", sdir.display())))?;
    let mut v: Vec<(String, PathBuf)> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter_map(|p| Some((p.file_stem()?.to_str()?.to_string(), p)))
        .filter(|(n, _)| only.is_none_or(|o| n.contains(o)))
        .collect();
    v.sort();
    if v.is_empty() {
        return Err(CliError::Input(format!(
            "no scenes{} in {}",
            only.map(|o| format!(" matching \"{o}\""))
                .unwrap_or_default(),
            sdir.display()
        )));
    }
    Ok(v)
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    if threads == Some(0) {
        return Err(CliError::Input("--threads must be at least 1".into()));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Input(format!("cannot start threads: {e}")))
}

/// Render `scene` jittered at `spp` and `seed` (None: the scene's), returning the film, time.
fn render_at(
    path: &Path,
    spp: u32,
    seed: Option<u64>,
    quiet: bool,
    what: &str,
) -> Result<(Film, f64, crate::scene::Settings), CliError> {
    let scene = load(path, Some(spp), Some(SamplerKind::Jittered), seed)?;
    let pb = progress_bar(scene.settings.height as u64, quiet, what);
    let t = Instant::now();
    let film = render(&scene, &|| pb.inc(1));
    pb.finish_and_clear();
    if film.non_finite > 0 {
        return Err(CliError::Failed(format!(
            "{}: {} samples were NaN or infinite",
            path.display(),
            film.non_finite
        )));
    }
    Ok((film, t.elapsed().as_secs_f64(), scene.settings))
}

fn square_at_most(x: f64) -> u32 {
    let r = x.max(1.0).sqrt().floor() as u32;
    r * r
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
        } => {
            super::fixtures_check::check(&a.dir, &list, spp, allow_stale, json.as_deref(), a.quiet)
        }
    })
}

fn check_square(spp: Option<u32>) -> Result<(), CliError> {
    match spp {
        Some(s) if s == 0 || !crate::sampling::is_square(s) => Err(CliError::Input(format!(
            "--spp {s}: the jittered sampler needs a square sample count"
        ))),
        _ => Ok(()),
    }
}

fn generate(
    dir: &Path,
    list: &[(String, PathBuf)],
    spp: Option<u32>,
    quiet: bool,
) -> Result<(), CliError> {
    check_square(spp)?;
    let ref_dir = dir.join("ref");
    std::fs::create_dir_all(&ref_dir)
        .map_err(|e| CliError::Input(format!("{}: {e}", ref_dir.display())))?;
    let start = Instant::now();
    println!(
        "{:<24} {:>9} {:>6} {:>9} {:>10}",
        "scene", "size", "spp", "time s", "EXR KiB"
    );
    for (name, path) in list {
        let prov_path = ref_dir.join(format!("{name}.json"));
        let old = Provenance::load(&prov_path).ok();
        let spp = match (spp, &old) {
            (Some(s), _) => s,
            (None, Some(p)) if (MIN_REF_SPP..=MAX_REF_SPP).contains(&p.spp) => p.spp,
            _ => {
                let (_, t16, _) = render_at(path, 16, None, true, name)?;
                let fit = REF_BUDGET_S / t16.max(1e-6) * 16.0;
                square_at_most(fit).clamp(MIN_REF_SPP, MAX_REF_SPP)
            }
        };
        let (film, secs, s) = render_at(path, spp, None, quiet, name)?;
        let exr_path = ref_dir.join(format!("{name}.exr"));
        write_exr(&exr_path, &ExrImage::from_film(&film, true))
            .map_err(|e| CliError::Input(format!("cannot write {}: {e}", exr_path.display())))?;
        let mean: Vec<[f32; 3]> = DiffImage::from_film(&film).rgb;
        let (scene_sha256, inputs_sha256) = hashes(path)?;
        let prov = Provenance {
            scene: format!(
                "scenes/{}",
                path.file_name().unwrap_or_default().to_string_lossy()
            ),
            scene_sha256,
            inputs_sha256,
            width: s.width,
            height: s.height,
            spp: s.spp,
            sampler: s.sampler.name().to_string(),
            seed: s.seed,
            max_depth: s.max_depth,
            snell_version: env!("CARGO_PKG_VERSION").to_string(),
            generated_utc: utc_now(),
            render_time_s: (secs * 1000.0).round() / 1000.0,
            exposure: ExposureRange::from_reference(&mean),
            check_spp: old.as_ref().map_or(CHECK_SPP, |p| p.check_spp),
            check_seed: s.seed.wrapping_add(1),
        };
        write_json(&prov_path, &prov)?;
        let kib = std::fs::metadata(&exr_path).map_or(0, |m| m.len()) / 1024;
        println!(
            "{:<24} {:>9} {:>6} {:>9.2} {:>10}",
            name,
            format!("{}x{}", s.width, s.height),
            s.spp,
            secs,
            kib
        );
    }
    println!(
        "generated {} reference(s) in {:.1} s",
        list.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Statistical diff of a fresh render against a stored reference at the pinned exposures.
pub fn diff_against(
    reference: &DiffImage,
    film: &Film,
    prov: &Provenance,
) -> Result<DiffReport, CliError> {
    let opts = DiffOptions {
        verdict: VerdictMode::Stats,
        exposure: Some((prov.exposure.start, prov.exposure.stop)),
        ..DiffOptions::default()
    };
    let test = DiffImage::from_film(film);
    diff(reference, &test, &opts)
        .map(|o| o.report)
        .map_err(|e| CliError::Input(e.to_string()))
}

/// Render a scene for `check` (same settings as its provenance, except spp and seed).
pub fn render_for_check(
    path: &Path,
    prov: &Provenance,
    spp: Option<u32>,
    quiet: bool,
    name: &str,
) -> Result<(Film, f64), CliError> {
    check_square(spp)?;
    let (film, secs, _) = render_at(
        path,
        spp.unwrap_or(prov.check_spp),
        Some(prov.check_seed),
        quiet,
        name,
    )?;
    Ok((film, secs))
}
