//! `snell conformance check DIR --renders RDIR`: the renderer's EXRs against the exact expected
//! images, by the same test as `snell validate` (pooled z over the masked pixels of every
//! independent replicate: the spread between pixels of independent replicates estimates the
//! variance of their mean), each case at its α share of one family α.

use super::export::{EXPECTED, MASK};
use super::manifest::{CaseEntry, Manifest};
use crate::Error;
use crate::validate::areas::antialiasing::pooled;
use crate::validate::case::Case;
use crate::validate::report::{Report, Summary};
use snell_core::output::{ExrImage, read_exr};
use std::path::Path;
use std::time::Instant;

/// Read an EXR whose size must be `w × h`, checking the header before reading the pixels (so
/// a hostile file cannot make us allocate more than the manifest's bounded image).
pub(crate) fn read_sized(path: &Path, w: u32, h: u32) -> Result<ExrImage, Error> {
    let bad = |m: String| Error::Input(format!("{}: {m}", path.display()));
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| bad(e.to_string()))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| bad("no image in the file".into()))?;
    let size = header.layer_size;
    if size.0 != w as usize || size.1 != h as usize {
        return Err(bad(format!(
            "image is {}x{}, the manifest says {w}x{h}",
            size.0, size.1
        )));
    }
    read_exr(path).map_err(|e| bad(e.to_string()))
}

fn channel<'a>(img: &'a ExrImage, name: &str, path: &Path) -> Result<&'a [f32], Error> {
    img.channel(name).ok_or_else(|| {
        Error::Input(format!(
            "{}: no channel {name:?} (has {})",
            path.display(),
            img.channels
                .iter()
                .map(|(n, _)| n.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
}

/// Judge one case's renders.
pub(crate) fn check_case(dir: &Path, renders: &Path, c: &CaseEntry) -> Result<Case, Error> {
    let t = Instant::now();
    let epath = dir.join(&c.expected);
    let exp = read_sized(&epath, c.width, c.height)?;
    let want = channel(&exp, EXPECTED, &epath)?;
    let mask = channel(&exp, MASK, &epath)?;
    let (mut est, mut oracle, mut non_finite) = (Vec::new(), Vec::new(), 0usize);
    for r in &c.replicates {
        let path = renders.join(&r.render);
        let img = read_sized(&path, c.width, c.height)?;
        let px = channel(&img, &c.channel, &path)?;
        for ((&v, &w), &m) in px.iter().zip(want).zip(mask) {
            if m > 0.5 {
                non_finite += usize::from(!v.is_finite());
                est.push(v as f64);
                oracle.push(w as f64);
            }
        }
    }
    let n = oracle.len() / c.replicates.len().max(1);
    let mut case = if est.len() < 2 {
        Case::custom(&c.test).note("fewer than 2 tested pixels")
    } else {
        pooled(&est, &oracle, 1.0, c.alpha)
            .samples(est.len() as u64 * c.spp as u64)
            .note(format!(
                "{n} pixels × {} replicates × {} spp",
                c.replicates.len(),
                c.spp
            ))
    };
    if non_finite > 0 || !case.statistic.is_finite() {
        case.pass = false;
        case = case.note(format!("{non_finite} NaN/Inf pixels"));
    }
    case.id = c.id.clone();
    case.area = c.area.clone();
    case.alpha = c.alpha;
    case.time_s = t.elapsed().as_secs_f64();
    Ok(case)
}

/// Judge every case of the manifest in `dir` against the renders in `renders`.
pub fn check(dir: &Path, renders: &Path) -> Result<Report, Error> {
    let start = Instant::now();
    let m = Manifest::read(dir).map_err(Error::Input)?;
    let cases = m
        .cases
        .iter()
        .map(|c| check_case(dir, renders, c))
        .collect::<Result<Vec<_>, _>>()?;
    let passed = cases.iter().filter(|c| c.pass).count();
    let mut provenance =
        crate::provenance::Provenance::of_this_process(env!("CARGO_PKG_VERSION"), "unknown");
    provenance.profile = Some(m.profile.clone());
    provenance.seed = Some(m.seed);
    Ok(Report {
        provenance,
        snell_version: env!("CARGO_PKG_VERSION").to_string(),
        profile: m.profile.clone(),
        seed: m.seed,
        duration_s: start.elapsed().as_secs_f64(),
        summary: Summary {
            total: cases.len(),
            passed,
            failed: cases.len() - passed,
            family_alpha: m.family_alpha,
            // Šidák over the exported cases of the manifest.
            budget: "exported".to_string(),
        },
        cases,
    })
}
