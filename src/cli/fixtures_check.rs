//! `snell fixtures check`: the table of scenes against their references.
//!
//! Row status: PASS, FAIL (the statistical diff rejects the render), STALE (the scene or a
//! mesh it names changed since the reference, or the reference's size no longer matches),
//! MISSING (no reference), ERROR (the scene cannot be loaded or rendered).
//! Exit: 2 if any ERROR; else 1 if any FAIL, or any STALE/MISSING without `--allow-stale`;
//! else 0.

use super::CliError;
use super::diff::write_json;
use super::fixtures::{diff_against, render_for_check};
use super::provenance::{Provenance, hashes};
use crate::diff::{DiffImage, DiffReport, Verdict};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub scene: String,
    pub status: &'static str,
    pub pooled_z: Option<f64>,
    pub pooled_p: Option<f64>,
    pub max_abs_z: Option<f64>,
    pub flip_mean: Option<f64>,
    pub time_s: f64,
    pub message: Option<String>,
    pub report: Option<DiffReport>,
}

fn row(scene: &str, status: &'static str, msg: impl Into<String>, t: f64) -> Row {
    Row {
        scene: scene.to_string(),
        status,
        pooled_z: None,
        pooled_p: None,
        max_abs_z: None,
        flip_mean: None,
        time_s: t,
        message: Some(msg.into()),
        report: None,
    }
}

fn check_one(dir: &Path, name: &str, path: &Path, spp: Option<u32>, quiet: bool) -> Row {
    let t0 = Instant::now();
    let secs = || t0.elapsed().as_secs_f64();
    let (exr, json) = (
        dir.join("ref").join(format!("{name}.exr")),
        dir.join("ref").join(format!("{name}.json")),
    );
    if !exr.exists() || !json.exists() {
        return row(name, "MISSING", "no reference", secs());
    }
    let prov = match Provenance::load(&json) {
        Ok(p) => p,
        Err(e) => return row(name, "STALE", e.to_string(), secs()),
    };
    match hashes(path) {
        Ok((_, inputs)) if inputs != prov.inputs_sha256 => {
            return row(
                name,
                "STALE",
                "scene or mesh changed since the reference",
                secs(),
            );
        }
        Err(e) => return row(name, "ERROR", e.to_string(), secs()),
        Ok(_) => {}
    }
    let reference = match DiffImage::load(&exr) {
        Ok(r) => r,
        Err(e) => return row(name, "STALE", e.to_string(), secs()),
    };
    let (film, _) = match render_for_check(path, &prov, spp, quiet, name) {
        Ok(f) => f,
        Err(CliError::Failed(m)) => return row(name, "FAIL", m, secs()),
        Err(e) => return row(name, "ERROR", e.to_string(), secs()),
    };
    if (film.width as usize, film.height as usize) != (reference.width, reference.height) {
        return row(
            name,
            "STALE",
            "reference size differs from the scene's",
            secs(),
        );
    }
    let report = match diff_against(&reference, &film, &prov) {
        Ok(r) => r,
        Err(e) => return row(name, "ERROR", e.to_string(), secs()),
    };
    let stats = report.stats.as_ref();
    Row {
        scene: name.to_string(),
        status: if report.verdict == Verdict::Fail {
            "FAIL"
        } else {
            "PASS"
        },
        pooled_z: stats.map(|s| s.pooled_z),
        pooled_p: stats.map(|s| s.pooled_p),
        max_abs_z: stats.map(|s| s.max_abs_z),
        flip_mean: report.flip.as_ref().map(|f| f.mean),
        time_s: secs(),
        message: report.reasons.first().cloned(),
        report: Some(report),
    }
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.prec$}"))
}

#[derive(Serialize)]
struct CheckJson<'a> {
    snell_version: &'static str,
    duration_s: f64,
    rows: &'a [Row],
}

pub fn check(
    dir: &Path,
    list: &[(String, PathBuf)],
    spp: Option<u32>,
    allow_stale: bool,
    json: Option<&Path>,
    quiet: bool,
) -> Result<(), CliError> {
    let start = Instant::now();
    println!(
        "{:<24} {:<8} {:>9} {:>10} {:>7} {:>9} {:>7}",
        "scene", "verdict", "pooled z", "p", "max|z|", "FLIP mean", "time s"
    );
    let mut rows = Vec::new();
    for (name, path) in list {
        let r = check_one(dir, name, path, spp, quiet);
        println!(
            "{:<24} {:<8} {:>9} {:>10} {:>7} {:>9} {:>7.2}{}",
            r.scene,
            r.status,
            opt(r.pooled_z, 2),
            r.pooled_p.map_or("-".into(), |p| format!("{p:.2e}")),
            opt(r.max_abs_z, 2),
            opt(r.flip_mean, 4),
            r.time_s,
            r.message
                .as_ref()
                .map(|m| format!("  {m}"))
                .unwrap_or_default()
        );
        rows.push(r);
    }
    let duration = start.elapsed().as_secs_f64();
    if let Some(p) = json {
        write_json(
            p,
            &CheckJson {
                snell_version: env!("CARGO_PKG_VERSION"),
                duration_s: duration,
                rows: &rows,
            },
        )?;
    }
    let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
    let (fail, stale, missing, error) = (
        count("FAIL"),
        count("STALE"),
        count("MISSING"),
        count("ERROR"),
    );
    println!(
        "{} scene(s): {} passed, {} failed, {} stale, {} missing, {} error(s) in {:.1} s",
        rows.len(),
        count("PASS"),
        fail,
        stale,
        missing,
        error,
        duration
    );
    let names = |s: &str| -> Vec<&str> {
        rows.iter()
            .filter(|r| r.status == s)
            .map(|r| r.scene.as_str())
            .collect()
    };
    if stale + missing > 0 {
        let mut n = names("STALE");
        n.extend(names("MISSING"));
        eprintln!(
            "snell: {} reference(s) stale or missing ({}): regenerate with `snell fixtures generate --only NAME` and commit fixtures/ref/",
            stale + missing,
            n.join(", ")
        );
    }
    if error > 0 {
        return Err(CliError::Input(format!(
            "could not check: {}",
            names("ERROR").join(", ")
        )));
    }
    if fail > 0 {
        return Err(CliError::Failed(format!(
            "fixtures check failed: {}",
            names("FAIL").join(", ")
        )));
    }
    if stale + missing > 0 && !allow_stale {
        return Err(CliError::Failed(
            "fixtures check: stale or missing references (use --allow-stale to report only)".into(),
        ));
    }
    Ok(())
}
