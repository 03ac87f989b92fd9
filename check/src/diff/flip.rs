//! Perceptual error: FLIP through NVIDIA's own C++ FLIP (the `nv-flip` crate, on the
//! vendored `nv-flip-sys` in vendor/, which adds a float entry point).
//!
//! - **LDR-FLIP** for 8-bit sRGB inputs: the bytes go to FLIP as they are. Other inputs
//!   (`--flip ldr` on EXR or 16-bit PNG) go as their linear values clamped to [0, 1], in f32.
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
//! Each tone-mapped exposure reaches LDR-FLIP as linear f32 values, with no sRGB encoding and
//! no rounding, as in NVIDIA's float pipeline (`LDR_FLIP` of current FLIP's `FLIP.h`, under the
//! FLIP tool and `flip-evaluator` 1.7: expose, tone-map, clamp, then linear RGB → YCxCz; see
//! vendor/nv-flip-sys/README.md). The tone map is evaluated in f64 here and in f32 there, a
//! difference of about 1e-7. Non-finite TEST values are set to 0 for FLIP (they fail the diff
//! anyway); negative values tone-map to 0.

use super::DiffError;
use serde::Serialize;
use snell_core::output::{Staged, write_rgb8_png};
use std::path::Path;

/// FLIP's default viewing condition: 0.7 m from a 0.7 m wide 4K monitor.
pub const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;
/// More exposures than this are never evaluated (an image with a vast dynamic range).
pub(crate) const MAX_EXPOSURES: usize = 64;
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
    pub(crate) start: f64,
    pub(crate) stop: f64,
    pub(crate) count: usize,
}

impl ExposureRange {
    /// `N = max(2, ⌈stop − start⌉)` exposures (at most [`MAX_EXPOSURES`]).
    pub(crate) fn new(start: f64, stop: f64) -> ExposureRange {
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

    /// The range the paper computes from the reference's luminance, exactly as NVIDIA's
    /// current FLIP (`FLIP.h`, run by flip-evaluator 1.7) does it, so an unpinned snell range
    /// is flip-evaluator's: `Y = 0.2126 R + 0.7152 G + 0.0722 B`, `Y_max` the largest and
    /// `Y_median` the sorted value at index `⌊n/2⌋` (the older C++ vendored with nv-flip-sys
    /// averaged the two middle values). Where FLIP would divide by a zero median (a mostly
    /// black image: `c_stop = ∞`), the median of the non-zero luminances is used instead; an
    /// all-black reference gets the range [0, 0]. Non-finite pixels are left out.
    pub(crate) fn from_reference(rgb: &[[f32; 3]]) -> ExposureRange {
        let mut y: Vec<f64> = rgb
            .iter()
            .map(flip_luminance)
            .filter(|y| y.is_finite())
            .collect();
        y.sort_by(f64::total_cmp);
        let max = y.last().copied().unwrap_or(0.0);
        if max <= 0.0 {
            return ExposureRange::new(0.0, 0.0);
        }
        let median = |v: &[f64]| v[v.len() / 2];
        let mut med = median(&y);
        if med <= 0.0 {
            let first = y.partition_point(|&v| v <= 0.0);
            med = median(&y[first..]);
        }
        let x_max = tone_map_inverse_085();
        ExposureRange::new((x_max / max).log2(), (x_max / med).log2())
    }

    pub(crate) fn exposures(&self) -> Vec<f64> {
        let step = (self.stop - self.start) / (self.count as f64 - 1.0);
        (0..self.count)
            .map(|i| self.start + i as f64 * step)
            .collect()
    }
}

/// The luminance FLIP's exposure range is computed from (FLIP's `linearRGB2Luminance`, the
/// Rec. 709 weights rounded to 4 digits).
fn flip_luminance(p: &[f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

/// FLIP's ACES tone map of one linear value, clamped to [0, 1].
pub(crate) fn tone_map(x: f64) -> f64 {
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
    pub(crate) p50: f64,
    pub p95: f64,
    pub(crate) p99: f64,
    pub(crate) max: f64,
    pub(crate) pixels_per_degree: f32,
    /// HDR-FLIP only.
    pub exposure: Option<ExposureRange>,
    /// Whether the exposure range was pinned (command line or fixture) or computed.
    pub(crate) exposure_pinned: bool,
}

fn to_flip_image(w: usize, h: usize, bytes: &[u8]) -> nv_flip::FlipImageRgb8 {
    nv_flip::FlipImageRgb8::with_data(w as u32, h as u32, bytes)
}

/// LDR-FLIP of two 8-bit sRGB images (RGB, packed). Returns the per-pixel error in [0, 1].
pub(crate) fn ldr_flip(w: usize, h: usize, reference: &[u8], test: &[u8]) -> Vec<f32> {
    let map = nv_flip::flip(
        to_flip_image(w, h, reference),
        to_flip_image(w, h, test),
        PIXELS_PER_DEGREE,
    );
    map.to_vec()
}

/// LDR-FLIP of two linear RGB images with values in [0, 1] (the caller clamps), in f32 all
/// the way. Returns the per-pixel error in [0, 1].
pub(crate) fn ldr_flip_linear(
    w: usize,
    h: usize,
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
) -> Vec<f32> {
    let (reference, test) = (
        ffi::Color3::new(w, h, reference),
        ffi::Color3::new(w, h, test),
    );
    ffi::flip_linear(reference, test, PIXELS_PER_DEGREE)
}

/// A linear image as LDR-FLIP takes it: non-finite values → 0, then clamped to [0, 1].
pub(crate) fn clamped_linear(rgb: &[[f32; 3]]) -> Vec<[f32; 3]> {
    let clamp = |c: f32| {
        if c.is_finite() {
            c.clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    rgb.iter().map(|p| p.map(clamp)).collect()
}

/// One exposure of HDR-FLIP: `2^exposure`, then the clamped tone map (non-finite → 0).
fn exposed(rgb: &[[f32; 3]], exposure: f64) -> Vec<[f32; 3]> {
    let scale = exposure.exp2();
    let one = |c: f32| {
        let c = if c.is_finite() { c as f64 } else { 0.0 };
        tone_map(c * scale) as f32
    };
    rgb.iter().map(|p| p.map(one)).collect()
}

/// HDR-FLIP of two linear images over `range`: the per-pixel maximum of LDR-FLIP.
pub(crate) fn hdr_flip(
    w: usize,
    h: usize,
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
    range: &ExposureRange,
) -> Vec<f32> {
    let mut best = vec![0.0f32; w * h];
    for c in range.exposures() {
        let map = ldr_flip_linear(w, h, &exposed(reference, c), &exposed(test, c));
        for (b, m) in best.iter_mut().zip(map) {
            *b = b.max(m);
        }
    }
    best
}

/// The float entry points of the vendored binding, behind owners that free what they hold.
mod ffi {
    use nv_flip_sys as sys;
    use std::ptr::NonNull;

    /// A colour image of the binding, `w × h`.
    pub(crate) struct Color3 {
        ptr: NonNull<sys::FlipImageColor3>,
        w: usize,
        h: usize,
    }

    impl Color3 {
        /// A `w × h` image of interleaved RGB floats, taken as they are.
        pub(crate) fn new(w: usize, h: usize, rgb: &[[f32; 3]]) -> Color3 {
            assert_eq!(rgb.len(), w * h, "image size");
            let (wu, hu) = (u32::try_from(w).unwrap(), u32::try_from(h).unwrap());
            // SAFETY: `rgb` holds `w·h` pixels of 3 contiguous f32 each, which is what the
            // constructor reads; it copies them and keeps no pointer.
            let p = unsafe { sys::flip_image_color3_new_f32(wu, hu, rgb.as_ptr().cast()) };
            let ptr = NonNull::new(p).expect("FLIP image allocation");
            Color3 { ptr, w, h }
        }
    }

    impl Drop for Color3 {
        fn drop(&mut self) {
            // SAFETY: the pointer came from the constructor and is freed once, here.
            unsafe { sys::flip_image_color3_free(self.ptr.as_ptr()) }
        }
    }

    /// An error map of the binding.
    struct ErrorMap(NonNull<sys::FlipImageFloat>);

    impl Drop for ErrorMap {
        fn drop(&mut self) {
            // SAFETY: as for `Color3`.
            unsafe { sys::flip_image_float_free(self.0.as_ptr()) }
        }
    }

    /// LDR-FLIP of two linear images of one size; FLIP overwrites both (with YCxCz), hence
    /// they are taken by value.
    pub(crate) fn flip_linear(reference: Color3, test: Color3, ppd: f32) -> Vec<f32> {
        let (w, h) = (reference.w, reference.h);
        assert_eq!((test.w, test.h), (w, h), "image sizes");
        // SAFETY: a null data pointer asks for a zero-filled `w × h` map (sizes fit u32, as
        // both images were built at this size).
        let p = unsafe { sys::flip_image_float_new(w as u32, h as u32, std::ptr::null()) };
        let map = ErrorMap(NonNull::new(p).expect("FLIP image allocation"));
        let mut out = vec![0.0f32; w * h];
        // SAFETY: the three images are live and `w × h` each, and `out` has room for the
        // `w·h` floats `get_data` writes.
        unsafe {
            let (r, t) = (reference.ptr.as_ptr(), test.ptr.as_ptr());
            sys::flip_image_float_flip_linear(map.0.as_ptr(), r, t, ppd);
            sys::flip_image_float_get_data(map.0.as_ptr(), out.as_mut_ptr());
        }
        out
    }
}

/// Mean, percentiles (linear interpolation between order statistics) and max of a map.
pub(crate) fn summarize(map: &[f32]) -> (f64, f64, f64, f64, f64) {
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

/// Stage the error map as a PNG with FLIP's magma colour map (it lands when `staged` is
/// committed, with the command's other outputs).
pub fn stage_error_map(
    staged: &mut Staged,
    path: &Path,
    w: usize,
    h: usize,
    map: &[f32],
) -> Result<(), DiffError> {
    let img = nv_flip::FlipImageFloat::with_data(w as u32, h as u32, map);
    let rgb = img.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    staged
        .stage(path, |out| write_rgb8_png(out, w as u32, h as u32, &rgb))
        .map_err(|e| DiffError::new(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use snell_core::output::srgb_encode;

    #[test]
    fn exposure_range_follows_the_paper() {
        let x_max = tone_map_inverse_085();
        assert!((tone_map(x_max) - 0.85).abs() < 1e-12);
        // Y_max = 4, Y_median = sorted[⌊4/2⌋] = 0.25 → stop − start = log2(16) = 4 exposures.
        let px: Vec<[f32; 3]> = [0.25f32, 0.1, 4.0, 0.2].iter().map(|&v| [v; 3]).collect();
        let r = ExposureRange::from_reference(&px);
        assert!((r.stop - r.start - 4.0).abs() < 1e-6, "{r:?}");
        assert_eq!(r.count, 4);
        // an odd count takes the middle value: sorted (0.1, 0.25, 4) → 0.25
        let odd = ExposureRange::from_reference(&px[..3]);
        assert!((odd.stop - (x_max / 0.25).log2()).abs() < 1e-6, "{odd:?}");
        // mostly black: the median of the lit pixels, never an infinite range
        let dark: Vec<[f32; 3]> = [0.0f32, 0.0, 0.0, 0.5, 2.0]
            .iter()
            .map(|&v| [v; 3])
            .collect();
        let d = ExposureRange::from_reference(&dark);
        assert!((d.stop - (x_max / 2.0).log2()).abs() < 1e-6, "{d:?}");
        assert_eq!(ExposureRange::from_reference(&[[0.0; 3]; 4]).count, 2);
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

    /// A reproducible pseudo-random byte pattern (an LCG; the values only need to vary).
    fn pattern_bytes(n: usize, seed: u32) -> Vec<u8> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (x >> 24) as u8
            })
            .collect()
    }

    /// FLIP's own decoding of an 8-bit sRGB value (`float(b) / 255`, then `sRGB2LinearRGB`, in
    /// f32), so that the float path sees exactly what the 8-bit path decodes internally.
    fn flip_srgb8_to_linear(bytes: &[u8]) -> Vec<[f32; 3]> {
        let dec = |b: u8| {
            let s = b as f32 / 255.0;
            if s <= 0.040_45 {
                s / 12.92
            } else {
                ((s + 0.055) / 1.055).powf(2.4)
            }
        };
        bytes
            .chunks(3)
            .map(|p| [dec(p[0]), dec(p[1]), dec(p[2])])
            .collect()
    }

    #[test]
    fn float_path_on_8bit_levels_equals_the_8bit_path() {
        let (w, h) = (23, 17);
        let r8 = pattern_bytes(w * h * 3, 1);
        // TEST: the reference with a third of its bytes moved by a few levels.
        let t8: Vec<u8> = r8
            .iter()
            .zip(pattern_bytes(w * h * 3, 2))
            .map(|(&r, n)| {
                if n % 3 == 0 {
                    r.saturating_add(n % 8)
                } else {
                    r
                }
            })
            .collect();
        let bytes = ldr_flip(w, h, &r8, &t8);
        let floats = ldr_flip_linear(w, h, &flip_srgb8_to_linear(&r8), &flip_srgb8_to_linear(&t8));
        let (mean, ..) = summarize(&bytes);
        assert!(mean > 1e-3, "the pair must differ: {mean}");
        // Both paths then run the same f32 operations on the same values (the decoding above
        // is FLIP's, with the same libm `powf`), so the maps are equal to the bit.
        let worst = bytes
            .iter()
            .zip(&floats)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(worst == 0.0, "max |8-bit − float| = {worst}");
    }

    #[test]
    fn differences_below_an_8bit_step_are_seen() {
        // Grey 0.18 and 0.1 % brighter on a patch: after the tone map both round to the same
        // 8-bit sRGB level, so an 8-bit pipeline would score exactly 0.
        let (w, h) = (32, 32);
        let a = vec![[0.18f32; 3]; w * h];
        let mut b = a.clone();
        for y in 8..24 {
            for x in 8..24 {
                b[y * w + x] = [0.18 * 1.001; 3];
            }
        }
        let range = ExposureRange::new(0.0, 0.0);
        let byte = |v: f32| (srgb_encode(tone_map(v as f64)) * 255.0).round();
        assert_eq!(byte(0.18), byte(0.18 * 1.001));
        let (mean, .., max) = summarize(&hdr_flip(w, h, &a, &b, &range));
        assert!(mean > 0.0 && max > 0.0, "mean {mean}, max {max}");
    }

    #[test]
    fn hdr_flip_grows_with_the_error() {
        let (w, h) = (24, 24);
        let a: Vec<[f32; 3]> = pattern_bytes(w * h, 3)
            .iter()
            .map(|&v| [0.05 + v as f32 / 64.0, 0.3, 0.1 + v as f32 / 128.0])
            .collect();
        let range = ExposureRange::from_reference(&a);
        let mut last = 0.0;
        for k in 1..=5 {
            let gain = 1.0 + 0.04 * k as f32;
            let b: Vec<[f32; 3]> = a
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    if i % w < w / 2 {
                        p.map(|c| c * gain)
                    } else {
                        *p
                    }
                })
                .collect();
            let (mean, ..) = summarize(&hdr_flip(w, h, &a, &b, &range));
            assert!(mean > last, "gain {gain}: mean {mean} after {last}");
            last = mean;
        }
    }

    #[test]
    fn ldr_inputs_are_cleaned_and_clamped() {
        let c = clamped_linear(&[[f32::NAN, -1.0, 2.0], [0.25, f32::INFINITY, 1.0]]);
        assert_eq!(c, vec![[0.0, 0.0, 1.0], [0.25, 0.0, 1.0]]);
        let (w, h) = (8, 8);
        let a = vec![[0.5f32, 0.2, 0.9]; w * h];
        assert!(ldr_flip_linear(w, h, &a, &a).iter().all(|&e| e == 0.0));
    }
}
