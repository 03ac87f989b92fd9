//! Perceptual error: FLIP through the `nv-flip` crate (NVIDIA's own C++ FLIP).
//!
//! - **LDR-FLIP** for 8-bit sRGB inputs: the bytes go to FLIP as they are.
//! - **HDR-FLIP** (Andersson et al., "Visualizing Errors in Rendered High Dynamic Range
//!   Images", 2021) for linear inputs: both images are exposed by `2^c` and tone-mapped with
//!   FLIP's ACES fit, `t(x) = (a x² + b x)/(d x² + e x + f)` with the 0.6 pre-exposure folded
//!   into the coefficients, then clamped to [0, 1]; LDR-FLIP is taken at `N` exposures evenly
//!   spaced from `c_start` to `c_stop`, and the per-pixel maximum is the HDR-FLIP error.
//!   As in the paper, `x_max` solves `t(x) = 0.85`, `c_start = log2(x_max / Y_max)`,
//!   `c_stop = log2(x_max / Y_median)` (luminance `Y` of the *reference*), and
//!   `N = max(2, ⌈c_stop − c_start⌉)`. The range can be pinned (`--exposure START:STOP`, and
//!   per fixture) so that scores stay comparable between runs.
//!
//! The binding takes 8-bit sRGB input only, so each tone-mapped exposure is sRGB-encoded and
//! rounded to 8 bits before FLIP decodes it back to linear. That rounding (≤ half an 8-bit
//! step) is the one difference from FLIP's float pipeline; identical inputs still score 0.
//! Non-finite TEST values are set to 0 for FLIP (they fail the diff anyway).

use super::DiffError;
use crate::output::{srgb_encode, write_atomically};
use serde::Serialize;
use std::path::Path;

/// FLIP's default viewing condition: 0.7 m from a 0.7 m wide 4K monitor.
pub const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;
/// More exposures than this are never evaluated (an image with a vast dynamic range).
pub const MAX_EXPOSURES: usize = 64;
/// FLIP's ACES coefficients (a, b, c, d, e, f) with the 0.6 pre-exposure cancellation.
const ACES: [f64; 6] = [
    0.6 * 0.6 * 2.51,
    0.6 * 0.03,
    0.0,
    0.6 * 0.6 * 2.43,
    0.6 * 0.59,
    0.14,
];

/// The exposure range of HDR-FLIP, in stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ExposureRange {
    pub start: f64,
    pub stop: f64,
    pub count: usize,
}

impl ExposureRange {
    /// `N = max(2, ⌈stop − start⌉)` exposures (at most [`MAX_EXPOSURES`]).
    pub fn new(start: f64, stop: f64) -> ExposureRange {
        let n = (stop - start).ceil();
        let count = if n.is_finite() {
            n.max(2.0) as usize
        } else {
            2
        };
        ExposureRange {
            start,
            stop,
            count: count.min(MAX_EXPOSURES),
        }
    }

    /// The range the paper computes from the reference's luminance. Zero-luminance pixels are
    /// left out of the median (a mostly black image would give `c_stop = ∞`); an all-black
    /// reference gets the range [0, 0].
    pub fn from_reference(rgb: &[[f32; 3]]) -> ExposureRange {
        let mut y: Vec<f64> = rgb
            .iter()
            .map(luminance)
            .filter(|&y| y > 0.0 && y.is_finite())
            .collect();
        if y.is_empty() {
            return ExposureRange::new(0.0, 0.0);
        }
        y.sort_by(f64::total_cmp);
        let median = y[y.len() / 2];
        let max = y[y.len() - 1];
        let x_max = tone_map_inverse_085();
        ExposureRange::new((x_max / max).log2(), (x_max / median).log2())
    }

    pub fn exposures(&self) -> Vec<f64> {
        let step = (self.stop - self.start) / (self.count as f64 - 1.0);
        (0..self.count)
            .map(|i| self.start + i as f64 * step)
            .collect()
    }
}

/// Luminance Y of linear sRGB (FLIP's linear RGB → XYZ matrix, D65).
pub fn luminance(p: &[f32; 3]) -> f64 {
    0.212_672_9 * p[0] as f64 + 0.715_152_2 * p[1] as f64 + 0.072_175_0 * p[2] as f64
}

/// FLIP's ACES tone map of one linear value, clamped to [0, 1].
pub fn tone_map(x: f64) -> f64 {
    let [a, b, c, d, e, f] = ACES;
    let x = x.max(0.0);
    ((a * x * x + b * x + c) / (d * x * x + e * x + f)).clamp(0.0, 1.0)
}

/// The larger root of `t(x) = 0.85`.
fn tone_map_inverse_085() -> f64 {
    let t = 0.85;
    let (a, b, c) = (
        ACES[0] - t * ACES[3],
        ACES[1] - t * ACES[4],
        ACES[2] - t * ACES[5],
    );
    let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let (r1, r2) = ((-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a));
    r1.max(r2)
}

/// Summary of an error map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlipReport {
    /// "ldr" or "hdr".
    pub mode: &'static str,
    pub mean: f64,
    pub p50: f64,
    pub p95: f64,
    pub p99: f64,
    pub max: f64,
    pub pixels_per_degree: f32,
    /// HDR-FLIP only.
    pub exposure: Option<ExposureRange>,
    /// Whether the exposure range was pinned (command line or fixture) or computed.
    pub exposure_pinned: bool,
}

fn to_flip_image(w: usize, h: usize, bytes: &[u8]) -> nv_flip::FlipImageRgb8 {
    nv_flip::FlipImageRgb8::with_data(w as u32, h as u32, bytes)
}

/// LDR-FLIP of two 8-bit sRGB images (RGB, packed). Returns the per-pixel error in [0, 1].
pub fn ldr_flip(w: usize, h: usize, reference: &[u8], test: &[u8]) -> Vec<f32> {
    let map = nv_flip::flip(
        to_flip_image(w, h, reference),
        to_flip_image(w, h, test),
        PIXELS_PER_DEGREE,
    );
    map.to_vec()
}

fn exposed_srgb8(rgb: &[[f32; 3]], exposure: f64) -> Vec<u8> {
    let scale = exposure.exp2();
    let mut out = Vec::with_capacity(rgb.len() * 3);
    for p in rgb {
        for &c in p {
            let c = if c.is_finite() { c as f64 } else { 0.0 };
            out.push((srgb_encode(tone_map(c * scale)) * 255.0).round() as u8);
        }
    }
    out
}

/// HDR-FLIP of two linear images over `range`: the per-pixel maximum of LDR-FLIP.
pub fn hdr_flip(
    w: usize,
    h: usize,
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
    range: &ExposureRange,
) -> Vec<f32> {
    let mut best = vec![0.0f32; w * h];
    for c in range.exposures() {
        let map = ldr_flip(w, h, &exposed_srgb8(reference, c), &exposed_srgb8(test, c));
        for (b, m) in best.iter_mut().zip(map) {
            *b = b.max(m);
        }
    }
    best
}

/// Mean, percentiles (linear interpolation between order statistics) and max of a map.
pub fn summarize(map: &[f32]) -> (f64, f64, f64, f64, f64) {
    if map.is_empty() {
        return (0.0, 0.0, 0.0, 0.0, 0.0);
    }
    let mut v: Vec<f64> = map.iter().map(|&x| x as f64).collect();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let pos = p * (v.len() - 1) as f64;
        let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
        v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
    };
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (mean, q(0.5), q(0.95), q(0.99), v[v.len() - 1])
}

/// Write the error map as a PNG with FLIP's magma colour map, atomically.
pub fn write_error_map(path: &Path, w: usize, h: usize, map: &[f32]) -> Result<(), DiffError> {
    let img = nv_flip::FlipImageFloat::with_data(w as u32, h as u32, map);
    let rgb = img.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    let out = ::image::RgbImage::from_raw(w as u32, h as u32, rgb)
        .ok_or_else(|| DiffError::new("error map size mismatch"))?;
    write_atomically(path, |tmp| {
        out.save_with_format(tmp, ::image::ImageFormat::Png)
            .map_err(std::io::Error::other)
    })
    .map_err(|e| DiffError::new(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_range_follows_the_paper() {
        let x_max = tone_map_inverse_085();
        assert!((tone_map(x_max) - 0.85).abs() < 1e-12);
        // Y_max = 4, Y_median = 0.25 → stop − start = log2(16) = 4 exposures.
        let px: Vec<[f32; 3]> = [0.1f32, 0.25, 4.0].iter().map(|&v| [v; 3]).collect();
        let r = ExposureRange::from_reference(&px);
        assert!((r.stop - r.start - 4.0).abs() < 1e-6, "{r:?}");
        assert_eq!(r.count, 4);
        assert_eq!(ExposureRange::new(1.0, 1.2).count, 2);
    }

    #[test]
    fn identical_images_score_zero_and_different_ones_do_not() {
        let (w, h) = (16, 16);
        let a: Vec<[f32; 3]> = (0..w * h).map(|i| [(i % 7) as f32 * 0.1; 3]).collect();
        let range = ExposureRange::from_reference(&a);
        let m = hdr_flip(w, h, &a, &a, &range);
        assert!(m.iter().all(|&e| e == 0.0));
        let b: Vec<[f32; 3]> = a.iter().map(|p| [p[0] * 2.0, p[1], p[2]]).collect();
        let (mean, ..) = summarize(&hdr_flip(w, h, &a, &b, &range));
        assert!(mean > 0.01, "{mean}");
    }
}
