//! `snell diff`: is a difference between two renders noise, bias, or a visible change?
//!
//! Three families of checks, all reported together:
//! - [`stats`]: per-pixel z-scores and a pooled bias test from variance channels (the default
//!   verdict whenever REF has variance channels);
//! - [`classic`]: RMSE, relative MSE, max abs, mean, and idiff's thresholds (the default verdict
//!   when REF has no variance, or whenever an idiff threshold is given);
//! - [`flip`]: LDR-/HDR-FLIP mean and percentiles, and the error map (a verdict only with
//!   `--flip-fail`).
//!
//! Whatever the mode, NaN or Inf in TEST fails the diff, and a size or channel mismatch is an
//! error (exit 2), never a comparison against black.

pub(crate) mod classic;
pub mod flip;
pub(crate) mod image;
pub(crate) mod report;
pub(crate) mod stats;

pub use classic::{ClassicReport, Thresholds, Verdict};
pub(crate) use flip::{ExposureRange, FlipReport};
pub use image::{DiffImage, SourceKind};
pub use report::DiffReport;
pub(crate) use stats::StatsReport;

use std::fmt;

/// Bad input to a diff (unreadable file, size or channel mismatch, broken reference): exit 2.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DiffError(pub(crate) String);

impl DiffError {
    pub(crate) fn new(m: impl Into<String>) -> Self {
        DiffError(m.into())
    }
    /// Prefix the message with `what: `.
    pub(crate) fn context(self, what: &str) -> Self {
        DiffError(format!("{what}: {}", self.0))
    }
}

impl fmt::Display for DiffError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DiffError {}

/// Which checks decide the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VerdictMode {
    /// Statistics if REF has variance channels and no idiff threshold was given; the classic
    /// thresholds if REF has no variance; both if it has variance and a threshold was given.
    #[default]
    Auto,
    Stats,
    Classic,
    Both,
}

/// Which FLIP to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlipMode {
    /// LDR-FLIP if both inputs are 8-bit PNGs, HDR-FLIP otherwise.
    #[default]
    Auto,
    Ldr,
    Hdr,
    Off,
}

/// Everything that shapes a diff.
#[derive(Debug, Clone, Default)]
pub struct DiffOptions {
    pub thresholds: Thresholds,
    /// An idiff threshold was given explicitly (makes the classic verdict count in `Auto`).
    pub classic_explicit: bool,
    pub verdict: VerdictMode,
    pub flip: FlipMode,
    /// Pinned HDR-FLIP exposure range (start, stop) in stops.
    pub exposure: Option<(f64, f64)>,
    /// Fail if the FLIP mean exceeds this.
    pub flip_fail: Option<f64>,
}

/// A finished diff: the report and, if FLIP ran, its error map.
#[derive(Debug, Clone)]
pub struct DiffOutcome {
    pub report: DiffReport,
    pub flip_map: Option<Vec<f32>>,
}

/// Count NaN/Inf values in an image's colour and alpha channels.
pub(crate) fn count_non_finite(img: &DiffImage) -> u64 {
    let rgb = img.rgb.iter().flatten().filter(|v| !v.is_finite()).count();
    let a = img
        .alpha
        .as_ref()
        .map_or(0, |a| a.iter().filter(|v| !v.is_finite()).count());
    (rgb + a) as u64
}

/// Diff `test` against `reference`.
pub fn diff(
    reference: &DiffImage,
    test: &DiffImage,
    opts: &DiffOptions,
) -> Result<DiffOutcome, DiffError> {
    image::check_compatible(reference, test)?;
    let bad_ref = count_non_finite(reference)
        + reference.variance.as_ref().map_or(0, |v| {
            v.iter()
                .flatten()
                .filter(|x| !x.is_finite() || **x < 0.0)
                .count() as u64
        });
    if bad_ref > 0 {
        return Err(DiffError::new(format!(
            "REF has {bad_ref} NaN, infinite or negative-variance values; a reference must be finite"
        )));
    }
    if let Some((a, b)) = opts.exposure
        && !(a.is_finite() && b.is_finite() && a <= b)
    {
        return Err(DiffError::new(format!(
            "exposure range {a}:{b} must be finite with START <= STOP"
        )));
    }
    let classic = classic::classic(reference, test, &opts.thresholds);
    let stats = stats::statistical(reference, test);
    let (flip, flip_map) = run_flip(reference, test, opts);
    let report = report::assemble(reference, test, opts, classic, stats, flip);
    Ok(DiffOutcome { report, flip_map })
}

fn run_flip(
    reference: &DiffImage,
    test: &DiffImage,
    opts: &DiffOptions,
) -> (Option<FlipReport>, Option<Vec<f32>>) {
    let (w, h) = (reference.width, reference.height);
    let ldr = match opts.flip {
        FlipMode::Off => return (None, None),
        FlipMode::Ldr => true,
        FlipMode::Hdr => false,
        FlipMode::Auto => reference.srgb8.is_some() && test.srgb8.is_some(),
    };
    let (map, exposure) = if ldr {
        let map = match (&reference.srgb8, &test.srgb8) {
            (Some(r), Some(t)) => flip::ldr_flip(w, h, r, t),
            _ => flip::ldr_flip_linear(
                w,
                h,
                &flip::clamped_linear(&reference.rgb),
                &flip::clamped_linear(&test.rgb),
            ),
        };
        (map, None)
    } else {
        let range = match opts.exposure {
            Some((a, b)) => ExposureRange::new(a, b),
            None => ExposureRange::from_reference(&reference.rgb),
        };
        let map = flip::hdr_flip(w, h, &reference.rgb, &test.rgb, &range);
        (map, Some(range))
    };
    let (mean, p50, p95, p99, max) = flip::summarize(&map);
    let report = FlipReport {
        mode: if ldr { "ldr" } else { "hdr" },
        mean,
        p50,
        p95,
        p99,
        max,
        pixels_per_degree: flip::PIXELS_PER_DEGREE,
        exposure,
        exposure_pinned: !ldr && opts.exposure.is_some(),
    };
    (Some(report), Some(map))
}
