//! Classic numeric metrics and idiff-style thresholds.
//!
//! Semantics follow OpenImageIO's `ImageBufAlgo::compare` and `idiff`, so an idiff command line
//! translates one to one:
//! - per value, `f = |t − r|` and `rel = f / mean(|t|, |r|)` (0 when both are 0);
//! - a *pixel* warns (fails) if, in any channel, `f > warn` **and** `rel > warnrelative`
//!   (`f > fail` and `rel > failrelative`); each pixel is counted at most once;
//! - the image FAILS if more than `failpercent` % of pixels fail (and more than
//!   `allowfailures` pixels), or if the largest `f` exceeds `hardfail`; otherwise it WARNS if more
//!   than `warnpercent` % warn or the largest `f` exceeds `hardwarn`; otherwise it PASSES.
//!
//! One deliberate difference: a NaN or Inf in TEST where REF is finite always fails (idiff
//! lets a NaN pixel pass against a finite reference). Such values are counted, excluded from
//! the sums, and reported. Values compared: R, G, B, and A when both images have it. For PNG
//! inputs the values are linear (sRGB-decoded), where idiff compares the encoded values.

use super::DiffImage;
use serde::Serialize;

/// idiff's thresholds; the defaults are idiff's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thresholds {
    pub fail: f64,
    pub fail_relative: f64,
    pub fail_percent: f64,
    pub hard_fail: f64,
    pub allow_failures: u64,
    pub warn: f64,
    pub warn_relative: f64,
    pub warn_percent: f64,
    pub hard_warn: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            fail: 1e-6,
            fail_relative: 0.0,
            fail_percent: 0.0,
            hard_fail: f64::INFINITY,
            allow_failures: 0,
            warn: 1e-6,
            warn_relative: 0.0,
            warn_percent: 0.0,
            hard_warn: f64::INFINITY,
        }
    }
}

/// The three-way verdict shared by every check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Verdict {
    Pass,
    Warn,
    Fail,
}

impl Verdict {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Warn => "WARN",
            Verdict::Fail => "FAIL",
        }
    }
}

/// ε in relative MSE `(t − r)² / (r² + ε)`: keeps dark pixels from dominating.
pub(crate) const RELMSE_EPSILON: f64 = 1e-2;

/// Every classic figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassicReport {
    /// Values compared per pixel (3, or 4 with alpha).
    pub(crate) channels: usize,
    pub mean_abs: f64,
    pub rmse: f64,
    pub relmse: f64,
    pub max_abs: f64,
    /// (x, y, channel name) of the largest difference.
    pub(crate) max_at: (usize, usize, String),
    /// idiff's PSNR: peak = max(1, largest |value| in either image).
    pub(crate) psnr: f64,
    pub(crate) mean_ref: f64,
    pub(crate) mean_test: f64,
    pub(crate) pixels_failed: u64,
    pub(crate) pixels_warned: u64,
    pub percent_failed: f64,
    pub(crate) percent_warned: f64,
    /// NaN or Inf values in TEST.
    pub(crate) non_finite_test: u64,
    pub(crate) thresholds: Thresholds,
    pub verdict: Verdict,
}

/// Compare `test` against `reference` (same size and layout; checked by the caller).
pub(crate) fn classic(reference: &DiffImage, test: &DiffImage, th: &Thresholds) -> ClassicReport {
    let with_alpha = reference.alpha.is_some() && test.alpha.is_some();
    let nch = if with_alpha { 4 } else { 3 };
    let names = ["R", "G", "B", "A"];
    let value = |img: &DiffImage, i: usize, c: usize| -> f64 {
        if c < 3 {
            img.rgb[i][c] as f64
        } else {
            img.alpha.as_ref().map_or(0.0, |a| a[i] as f64)
        }
    };
    let (mut sum, mut sum2, mut sumrel, mut sum_r, mut sum_t) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut max_abs, mut max_at, mut peak) = (0.0f64, (0, 0, 0), 1.0f64);
    let (mut failed, mut warned, mut non_finite, mut finite_values) = (0u64, 0u64, 0u64, 0u64);
    for i in 0..reference.pixels() {
        let (mut pf, mut pw) = (false, false);
        for c in 0..nch {
            let r = value(reference, i, c);
            let t = value(test, i, c);
            if !t.is_finite() {
                non_finite += 1;
                pf = true;
                pw = true;
                continue;
            }
            finite_values += 1;
            let f = (t - r).abs();
            let meanabs = 0.5 * (t.abs() + r.abs());
            let rel = if meanabs > 0.0 { f / meanabs } else { 0.0 };
            sum += f;
            sum2 += f * f;
            sumrel += f * f / (r * r + RELMSE_EPSILON);
            sum_r += r;
            sum_t += t;
            peak = peak.max(r.abs()).max(t.abs());
            if f > max_abs {
                max_abs = f;
                max_at = (i % reference.width, i / reference.width, c);
            }
            pw |= f > th.warn && rel > th.warn_relative;
            pf |= f > th.fail && rel > th.fail_relative;
        }
        failed += pf as u64;
        warned += pw as u64;
    }
    let n = finite_values.max(1) as f64;
    let npix = reference.pixels() as f64;
    let rmse = (sum2 / n).sqrt();
    let verdict = if non_finite > 0
        || (failed as f64 > th.fail_percent / 100.0 * npix && failed > th.allow_failures)
        || max_abs > th.hard_fail
    {
        Verdict::Fail
    } else if warned as f64 > th.warn_percent / 100.0 * npix || max_abs > th.hard_warn {
        Verdict::Warn
    } else {
        Verdict::Pass
    };
    ClassicReport {
        channels: nch,
        mean_abs: sum / n,
        rmse,
        relmse: sumrel / n,
        max_abs,
        max_at: (max_at.0, max_at.1, names[max_at.2].to_string()),
        psnr: if rmse > 0.0 {
            20.0 * (peak / rmse).log10()
        } else {
            f64::INFINITY
        },
        mean_ref: sum_r / n,
        mean_test: sum_t / n,
        pixels_failed: failed,
        pixels_warned: warned,
        percent_failed: 100.0 * failed as f64 / npix,
        percent_warned: 100.0 * warned as f64 / npix,
        non_finite_test: non_finite,
        thresholds: *th,
        verdict,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diff::SourceKind;

    fn img(v: &[f32]) -> DiffImage {
        DiffImage {
            width: v.len(),
            height: 1,
            layout: vec!["R".into(), "G".into(), "B".into()],
            rgb: v.iter().map(|&x| [x; 3]).collect(),
            alpha: None,
            variance: None,
            variance_dof: None,
            srgb8: None,
            kind: SourceKind::Exr,
            ignored_channels: vec![],
        }
    }

    #[test]
    fn a_pixel_fails_only_when_both_absolute_and_relative_thresholds_are_exceeded() {
        let r = img(&[1.0, 1.0, 100.0, 0.0]);
        let t = img(&[1.0, 1.05, 100.5, 0.0]);
        let th = Thresholds {
            fail: 0.01,
            fail_relative: 0.01,
            warn: 0.01,
            ..Thresholds::default()
        };
        let c = classic(&r, &t, &th);
        // 1.05 vs 1: f = 0.05 > 0.01, rel ≈ 0.049 > 0.01 → fails; 100.5 vs 100: rel 0.005 → not.
        assert_eq!(c.pixels_failed, 1);
        assert_eq!(c.pixels_warned, 2);
        assert_eq!(c.verdict, Verdict::Fail);
        let th = Thresholds {
            fail_percent: 25.0,
            ..th
        };
        // 1 of 4 pixels = 25 %, not more than 25 % → warns only.
        assert_eq!(classic(&r, &t, &th).verdict, Verdict::Warn);
    }

    #[test]
    fn hardfail_fails_on_one_pixel_and_nan_always_fails() {
        let r = img(&[0.5, 0.5]);
        let t = img(&[0.5, 0.9]);
        let th = Thresholds {
            fail_percent: 60.0,
            hard_fail: 0.3,
            ..Thresholds::default()
        };
        assert_eq!(classic(&r, &t, &th).verdict, Verdict::Fail);
        let t = img(&[0.5, f32::NAN]);
        let c = classic(&r, &t, &Thresholds::default());
        assert_eq!(c.non_finite_test, 3);
        assert_eq!(c.verdict, Verdict::Fail);
        assert_eq!(c.max_abs, 0.0);
    }
}
