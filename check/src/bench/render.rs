//! `snell bench render`: render throughput (Msamples/s) of the Mitsuba race scenes
//! (`benchmarks/scenes/race_*.json`) and the fixtures, on one thread and on all, best of a few
//! runs, as a table and optionally JSON, so a change's effect on speed shows without Python.

use crate::Error as CliError;
use crate::json::write_json;
use crate::progress::progress_bar;
use serde::Serialize;
use snell_core::output::refuse_overwrite;
use snell_core::render::render;
use snell_core::scene::{Scene, load_with_overrides};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `snell bench render` renders and how.
#[derive(Debug, Clone)]
pub struct RenderBenchOptions {
    /// Scene files; empty means [`default_scenes`].
    pub scenes: Vec<PathBuf>,
    /// Samples per pixel for every scene (`None`: each scene's own).
    pub spp: Option<u32>,
    /// Runs per scene and thread count; the fastest is reported, with the slowest beside it.
    pub repeat: u32,
    /// Thread counts to measure (each ≥ 1).
    pub threads: Vec<usize>,
    /// Also write the rows as JSON here.
    pub json: Option<PathBuf>,
    pub quiet: bool,
}

/// One scene at one thread count.
#[derive(Debug, Clone, Serialize)]
pub struct RenderBenchRow {
    pub(crate) scene: String,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) spp: u32,
    pub(crate) threads: usize,
    pub(crate) runs: u32,
    /// Seconds of the fastest and the slowest run (the render alone: no loading or writing).
    pub(crate) best_s: f64,
    pub(crate) worst_s: f64,
    /// Samples (pixels × spp) per second of the fastest run, in millions.
    pub(crate) msamples_per_s: f64,
}

/// The JSON report.
#[derive(Debug, Serialize)]
struct Report<'a> {
    tool: &'static str,
    rows: &'a [RenderBenchRow],
}

/// The race scenes, then every fixture scene, relative to the working directory (the
/// repository's root), each list sorted by name.
pub(crate) fn default_scenes() -> Result<Vec<PathBuf>, CliError> {
    let mut all = Vec::new();
    for (dir, prefix) in [("benchmarks/scenes", "race_"), ("fixtures/scenes", "")] {
        let entries = std::fs::read_dir(dir).map_err(|e| {
            CliError::Input(format!(
                "{dir}: {e} (run from the repository's root, or name scenes with --scene)"
            ))
        })?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension().is_some_and(|x| x == "json")
                    && p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with(prefix))
            })
            .collect();
        found.sort();
        all.extend(found);
    }
    Ok(all)
}

/// The scene's name in the table: its file stem.
fn name_of(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into(),
    )
}

pub fn run(a: RenderBenchOptions) -> Result<Vec<RenderBenchRow>, CliError> {
    if a.repeat == 0 || a.threads.contains(&0) {
        return Err(CliError::Input(
            "--repeat and --threads must be at least 1".into(),
        ));
    }
    let paths = if a.scenes.is_empty() {
        default_scenes()?
    } else {
        a.scenes.clone()
    };
    if let Some(json) = &a.json {
        let inputs: Vec<(&str, &Path)> = paths.iter().map(|p| ("--scene", p.as_path())).collect();
        refuse_overwrite(&inputs, &[("--json", json)]).map_err(CliError::Input)?;
    }
    // Every scene is loaded (and every error reported) before any work or progress starts.
    let mut scenes: Vec<(String, Scene)> = Vec::with_capacity(paths.len());
    for p in &paths {
        let scene = load_with_overrides(p, a.spp, None, None).map_err(CliError::Input)?;
        scenes.push((name_of(p), scene));
    }
    let mut pools = Vec::with_capacity(a.threads.len());
    for &n in &a.threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| CliError::Input(format!("cannot start {n} threads: {e}")))?;
        pools.push((n, pool));
    }
    let total = (scenes.len() * pools.len()) as u64 * a.repeat as u64;
    let pb = progress_bar(total, a.quiet, "bench render");
    let mut rows = Vec::new();
    for (name, scene) in &scenes {
        let s = scene.settings;
        for (n, pool) in &pools {
            pb.set_message(format!("bench render {name}, {n} thread(s)"));
            let (mut best, mut worst) = (f64::INFINITY, 0.0f64);
            for _ in 0..a.repeat {
                let t = Instant::now();
                let film = pool.install(|| render(scene, &|| {}));
                let secs = t.elapsed().as_secs_f64();
                std::hint::black_box(&film);
                best = best.min(secs);
                worst = worst.max(secs);
                pb.inc(1);
            }
            let samples = s.width as f64 * s.height as f64 * s.spp as f64;
            rows.push(RenderBenchRow {
                scene: name.clone(),
                width: s.width,
                height: s.height,
                spp: s.spp,
                threads: *n,
                runs: a.repeat,
                best_s: best,
                worst_s: worst,
                msamples_per_s: samples / best / 1e6,
            });
        }
    }
    pb.finish_and_clear();
    print!("{}", table(&rows));
    if let Some(path) = &a.json {
        write_json(
            path,
            &Report {
                tool: "snell bench render",
                rows: &rows,
            },
        )?;
        println!("wrote {}", path.display());
    }
    Ok(rows)
}

/// The rows as a text table: one line per scene and thread count.
pub(crate) fn table(rows: &[RenderBenchRow]) -> String {
    let mut out = format!(
        "{:<20} {:>9} {:>5} {:>7} {:>10} {:>10} {:>11}\n",
        "scene", "pixels", "spp", "threads", "best s", "worst s", "Msamples/s"
    );
    for r in rows {
        out.push_str(&format!(
            "{:<20} {:>9} {:>5} {:>7} {:>10.4} {:>10.4} {:>11.3}\n",
            r.scene,
            format!("{}x{}", r.width, r.height),
            r.spp,
            r.threads,
            r.best_s,
            r.worst_s,
            r.msamples_per_s
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_has_a_line_per_row_with_the_rate_of_the_best_run() {
        let row = RenderBenchRow {
            scene: "race_soft_shadow".into(),
            width: 96,
            height: 96,
            spp: 16,
            threads: 1,
            runs: 3,
            best_s: 0.25,
            worst_s: 0.5,
            msamples_per_s: 96.0 * 96.0 * 16.0 / 0.25 / 1e6,
        };
        let t = table(&[row.clone(), RenderBenchRow { threads: 2, ..row }]);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[1].contains("race_soft_shadow") && lines[1].contains("96x96"));
        assert!(lines[1].trim_end().ends_with("0.590"), "{}", lines[1]);
    }
}
