//! `snell conformance check DIR --renders RDIR`: the renderer's EXRs against the exact expected
//! images, by the same test as `snell validate` (pooled z over the masked pixels of every
//! independent replicate: the spread between pixels of independent replicates estimates the
//! variance of their mean), each case at its α share of one family α.

use super::cases::{GREY, Test};
use super::export::{EXPECTED, MASK};
use super::manifest::{CaseEntry, Manifest};
use super::part::{ConformanceRun, infinities, summary};
use super::profile::profile_test;
use crate::Error;
use crate::shard::Shard;
use crate::validate::areas::antialiasing::pooled;
use crate::validate::areas::convergence::slope_verdict;
use crate::validate::case::{Case, test};
use crate::validate::report::Report;
use crate::validate::stat;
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

/// The channel `name` of a render: `R`, or `grey` = (R + G + B) / 3.
fn read_channel(img: &ExrImage, name: &str, path: &Path) -> Result<Vec<f64>, Error> {
    if name != GREY {
        return Ok(channel(img, name, path)?
            .iter()
            .map(|&v| v as f64)
            .collect());
    }
    let (r, g, b) = (
        channel(img, "R", path)?,
        channel(img, "G", path)?,
        channel(img, "B", path)?,
    );
    Ok(r.iter()
        .zip(g)
        .zip(b)
        .map(|((r, g), b)| (*r as f64 + *g as f64 + *b as f64) / 3.0)
        .collect())
}

/// The variance of each pixel's mean of channel `name` (`variance.R`, as `snell render
/// --variance` writes it), when the render carries it. For `grey` none is used: the channels of
/// one pixel are correlated (grey scenes give equal R, G, B), so their variances do not add;
/// the spread between pixels is used instead.
fn variance_channel<'a>(img: &'a ExrImage, name: &str) -> Option<&'a [f32]> {
    if name == GREY {
        return None;
    }
    img.channel(&format!("variance.{name}"))
}

/// A one-sample pixel of a binomial case must be 0 or 1 (the reflected radiance is exactly 1,
/// the refracted exactly 0) up to this much f32 rounding of the renderer's weights.
pub(crate) const BINARY_TOL: f64 = 1e-3;

/// Judge one case's renders: its own test, then its profile test if it has one.
pub(crate) fn check_case(dir: &Path, renders: &Path, c: &CaseEntry) -> Result<Vec<Case>, Error> {
    let t = Instant::now();
    let epath = dir.join(&c.expected);
    let exp = read_sized(&epath, c.width, c.height)?;
    let want = channel(&exp, EXPECTED, &epath)?;
    let mask = channel(&exp, MASK, &epath)?;
    let (mut est, mut oracle, mut non_finite) = (Vec::new(), Vec::new(), 0usize);
    // The renders' own variance of each pixel's mean, when every replicate carries it.
    let mut vars = Some(Vec::new());
    // Each replicate's spp and the range of its pixels in `est` (an spp ladder reads them
    // apart), and the samples behind all of them.
    let (mut ranges, mut samples) = (Vec::new(), 0u64);
    for r in &c.replicates {
        let start = est.len();
        let path = renders.join(&r.render);
        let img = read_sized(&path, c.width, c.height)?;
        let px = read_channel(&img, &c.channel, &path)?;
        let var = variance_channel(&img, &c.channel);
        if var.is_none() {
            vars = None;
        }
        for (k, ((&v, &w), &m)) in px.iter().zip(want).zip(mask).enumerate() {
            if m > 0.5 {
                non_finite += usize::from(!v.is_finite());
                est.push(v);
                oracle.push(w as f64);
                if let (Some(vs), Some(var)) = (vars.as_mut(), var) {
                    vs.push(var[k] as f64);
                }
            }
        }
        ranges.push((r.spp(c), start..est.len()));
        samples += (est.len() - start) as u64 * r.spp(c) as u64;
    }
    let n = oracle.len() / c.replicates.len().max(1);
    let test = Test::parse(&c.test).expect("the manifest was validated");
    let what = if test == Test::Slope {
        let spp = || c.replicates.iter().map(|r| r.spp(c));
        format!(
            "{n} pixels × {} renders at {}–{} spp",
            c.replicates.len(),
            spp().min().unwrap_or(0),
            spp().max().unwrap_or(0)
        )
    } else {
        format!(
            "{n} pixels × {} replicates × {} spp",
            c.replicates.len(),
            c.spp
        )
    };
    let mut case = if est.len() < 2 {
        Case::custom(&c.test).note("fewer than 2 tested pixels")
    } else {
        match (test, &vars) {
            (Test::Slope, _) => {
                let s = c.slope.expect("the manifest was validated");
                slope_verdict(
                    &format!("{}: RMSE vs spp", c.id),
                    &c.id,
                    ladder_rmse(&est, &oracle, &ranges),
                    s.theory,
                    s.rival,
                    c.alpha,
                    "",
                )
            }
            (Test::PooledZ | Test::Z, Some(vs)) => {
                let n = est.len() as f64;
                let (m, w) = (est.iter().sum::<f64>() / n, oracle.iter().sum::<f64>() / n);
                let se = vs.iter().sum::<f64>().sqrt() / n;
                Case::z(&c.test, w, m, se, c.alpha)
                    .note("stderr from the renders' variance channels")
            }
            (Test::PooledZ, None) => pooled(&est, &oracle, 1.0, c.alpha),
            (Test::Z, None) => {
                let (m, se) = stat::mean_se(&est);
                let w = oracle.iter().sum::<f64>() / oracle.len() as f64;
                Case::z(test::Z, w, m, se, c.alpha)
            }
            (Test::Binomial, _) => {
                let p0 = oracle.iter().sum::<f64>() / oracle.len() as f64;
                let k = est.iter().filter(|v| **v > 0.5).count() as u64;
                let off = est
                    .iter()
                    .filter(|v| v.abs() > BINARY_TOL && (*v - 1.0).abs() > BINARY_TOL)
                    .count();
                let mut b = Case::binomial(p0, k, est.len() as u64, c.alpha);
                if off > 0 {
                    b.pass = false;
                    b = b.note(format!(
                        "{off} pixels neither 0 nor 1 (a one-sample pixel of this scene is 0 \
                         or 1: is the pixel filter a box?)"
                    ));
                }
                b
            }
        }
        .samples(samples)
        .note(what)
    };
    if non_finite > 0 {
        case.pass = false;
        case = case.note(format!("{non_finite} NaN/Inf pixels"));
    } else if !case.statistic.is_finite() {
        case.pass = false;
        case = case
            .note("the statistic is not finite (every pixel equal, and not the expected value)");
    }
    case.id = c.id.clone();
    case.area = c.area.clone();
    case.alpha = c.alpha;
    case.time_s = t.elapsed().as_secs_f64();
    let mut out = vec![case];
    if let Some(p) = &c.profile {
        let d: Vec<f64> = est.iter().zip(&oracle).map(|(e, o)| e - o).collect();
        let mut prof = profile_test(&d, &oracle, p.alpha);
        if non_finite > 0 {
            prof.pass = false;
        }
        prof.id = format!("{}.profile", c.id);
        prof.area = c.area.clone();
        prof.time_s = t.elapsed().as_secs_f64();
        out.push(prof);
    }
    Ok(out)
}

/// `(spp, RMSE)` of an spp ladder, one point per distinct spp (renders of one spp pooled),
/// in increasing spp; `ranges` gives each render's spp and its pixels in `est`.
fn ladder_rmse(
    est: &[f64],
    oracle: &[f64],
    ranges: &[(u32, std::ops::Range<usize>)],
) -> Vec<(f64, f64)> {
    let mut by_spp: std::collections::BTreeMap<u32, (f64, usize)> = Default::default();
    for (spp, range) in ranges {
        let e = by_spp.entry(*spp).or_default();
        for k in range.clone() {
            e.0 += (est[k] - oracle[k]).powi(2);
            e.1 += 1;
        }
    }
    by_spp
        .into_iter()
        .filter(|(_, (_, n))| *n > 0)
        .map(|(spp, (se, n))| (spp as f64, (se / n as f64).sqrt()))
        .collect()
}

/// Judge every case of the manifest in `dir` (those of `shard` only, if given) against the
/// renders in `renders`; `renderer` names who rendered them, if known. Each case is judged at
/// the α the manifest gives it, whatever the shard.
pub fn check(
    dir: &Path,
    renders: &Path,
    shard: Option<Shard>,
    renderer: Option<String>,
) -> Result<Report, Error> {
    let start = Instant::now();
    let (m, manifest_sha256) = Manifest::read_hashed(dir).map_err(Error::Input)?;
    let mine: Vec<&CaseEntry> = match shard {
        Some(s) => s.slice(m.cases.iter().collect()),
        None => m.cases.iter().collect(),
    };
    let cases = mine
        .into_iter()
        .map(|c| check_case(dir, renders, c))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
    let mut provenance =
        crate::provenance::Provenance::of_this_process(env!("CARGO_PKG_VERSION"), "unknown");
    provenance.profile = Some(m.profile.clone());
    provenance.seed = Some(m.seed);
    provenance.shard = shard.map(|s| s.to_string());
    Ok(Report {
        provenance,
        snell_version: env!("CARGO_PKG_VERSION").to_string(),
        profile: m.profile.clone(),
        seed: m.seed,
        duration_s: start.elapsed().as_secs_f64(),
        summary: summary(&cases, m.family_alpha),
        conformance: Some(ConformanceRun {
            manifest_sha256,
            format: m.format,
            renderer,
            tests: m.tests(),
            shard,
            infinite: infinities(&cases),
        }),
        cases,
    })
}
