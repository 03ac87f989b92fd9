//! Sampling (FCG 13.4.1–13.4.2): sample patterns on the unit square, the Fisher–Yates shuffle
//! that decorrelates dimensions, and the seeding that makes every sample a pure function of
//! (seed, pixel, dimension) — hence renders independent of thread count and scheduling.
//!
//! Sampling functions take their random numbers (or an explicit generator) as arguments, so
//! oracles and tests can drive them.

mod patterns;
mod rng;

use patterns::{Pattern, pattern_into};
pub use patterns::{pattern, shuffle};
pub use rng::{SampleRng, SplitMix64, splitmix64, uniform_f32};

use crate::scene::format::SamplerKind;
use glam::Vec2;

/// Dimension numbers: each kind of random decision draws from its own stream.
pub mod dim {
    /// Position within the pixel.
    pub const PIXEL: u32 = 0;
    /// Point on the lens.
    pub const LENS: u32 = 1;
    /// Time within the shutter.
    pub const TIME: u32 = 2;
    /// First dimension for per-light and per-bounce sets.
    pub const FIRST_FREE: u32 = 3;
}

/// The sample sets of one pixel: the pixel pattern, and on request one shuffled jittered set
/// per further dimension (FCG 13.4.2: "shuffled against the pixel set").
///
/// The `spp` samples are `spp / batch` independent batches of `batch` consecutive samples:
/// every set is the concatenation of one complete set per batch, drawn in turn from the
/// dimension's generator, so batch means are independent, identically distributed estimates
/// of the pixel and their spread estimates the variance of the pixel mean honestly
/// (docs/conventions.md#variance-of-the-mean). With `batch == spp` (one batch) the sets are
/// exactly the single stratified sets of FCG 13.4.
#[derive(Debug, Clone, Copy)]
pub struct PixelSampler {
    pub kind: SamplerKind,
    pub spp: u32,
    /// Samples per batch: divides `spp`; a square for the stratified samplers.
    pub batch: u32,
    pub seed: u64,
    /// Linear pixel index `j · width + i`.
    pub pixel: u64,
}

impl PixelSampler {
    /// Number of batches.
    pub(crate) fn batches(&self) -> u32 {
        self.spp / self.batch.max(1)
    }

    /// The pixel-position set: `spp` points in `[0, 1)²` by the chosen sampler, batch by batch.
    /// - random: `spp` independent points (any split of them is independent batches);
    /// - jittered: one `√batch × √batch` jittered set per batch;
    /// - regular: the `√spp × √spp` grid's centres, reordered so batch `b` is the sub-grid of
    ///   every `√spp/√batch`-th cell from offset `b` (the positions, and so the pixel's
    ///   quadrature, are the full grid's whatever the batch).
    pub fn pixel_set(&self) -> Vec<Vec2> {
        let mut out = Vec::with_capacity(self.spp as usize);
        self.pixel_set_into(&mut out);
        out
    }

    /// [`PixelSampler::pixel_set`] into `out` (cleared first), reusing its allocation.
    pub(crate) fn pixel_set_into(&self, out: &mut Vec<Vec2>) {
        out.clear();
        let mut rng = SampleRng::new(self.seed, self.pixel, dim::PIXEL);
        let one_batch = self.batch >= self.spp;
        match self.kind {
            SamplerKind::Random => pattern_into(self.kind, self.spp, &mut rng, out),
            _ if one_batch => pattern_into(self.kind, self.spp, &mut rng, out),
            SamplerKind::Jittered => {
                let pattern = Pattern::new(self.kind, self.batch);
                for _ in 0..self.batches() {
                    pattern.draw_into(&mut rng, out);
                }
            }
            SamplerKind::Regular => interleaved_into(
                &pattern(self.kind, self.spp, &mut rng),
                self.spp,
                self.batch,
                out,
            ),
        }
    }

    /// The set for dimension `d`: per batch, a jittered (or, for a non-square batch, random)
    /// pattern, shuffled with Fisher–Yates so its k-th point is uncorrelated with the pixel
    /// set's k-th.
    pub fn dimension_set(&self, d: u32) -> Vec<Vec2> {
        let mut out = Vec::with_capacity(self.spp as usize);
        self.dimension_set_into(d, &mut out);
        out
    }

    /// [`PixelSampler::dimension_set`] into `out` (cleared first), reusing its allocation.
    pub(crate) fn dimension_set_into(&self, d: u32, out: &mut Vec<Vec2>) {
        out.clear();
        let mut rng = SampleRng::new(self.seed, self.pixel, d);
        let m = self.batch.clamp(1, self.spp.max(1));
        let kind = if is_square(m) {
            SamplerKind::Jittered
        } else {
            SamplerKind::Random
        };
        // The SharedShuffle mutant: one permutation per (pixel, batch) for every dimension;
        // each set is still shuffled against the pixel set, but sample k of two dimensions
        // comes from one cell.
        let mut shared = crate::mutant::active(crate::mutant::Mutant::SharedShuffle)
            .then(|| SampleRng::new(self.seed, self.pixel, u32::MAX));
        let unshuffled = crate::mutant::active(crate::mutant::Mutant::Unshuffled);
        let pattern = Pattern::new(kind, m);
        out.reserve(self.spp as usize);
        for b in 0..(self.spp / m) as usize {
            pattern.draw_into(&mut rng, out);
            let set = &mut out[b * m as usize..];
            if let Some(shared) = &mut shared {
                shuffle(set, shared);
            } else if !unshuffled {
                shuffle(set, &mut rng);
            }
        }
    }
}

/// The `n`-point grid `grid` (row-major, side `s = √n`) reordered into `n / m` batches of
/// `m = t²` points: batch `b = (bx, by)` holds the cells `(bx + a·g, by + c·g)`, `g = s / t`,
/// `a, c < t` (a coarse `t × t` grid, offset by `b` fine cells), appended to `out`.
fn interleaved_into(grid: &[Vec2], n: u32, m: u32, out: &mut Vec<Vec2>) {
    let s = (n as f64).sqrt().round() as usize;
    let t = (m as f64).sqrt().round() as usize;
    assert!(
        t > 0 && s.is_multiple_of(t),
        "a regular batch is a sub-grid of the pixel's grid"
    );
    let g = s / t;
    out.reserve(grid.len());
    for by in 0..g {
        for bx in 0..g {
            for c in 0..t {
                for a in 0..t {
                    out.push(grid[(by + c * g) * s + bx + a * g]);
                }
            }
        }
    }
}

/// Whether `n` is a perfect square.
pub fn is_square(n: u32) -> bool {
    let r = n.isqrt();
    r * r == n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampler(kind: SamplerKind, spp: u32, batch: u32) -> PixelSampler {
        PixelSampler {
            kind,
            spp,
            batch,
            seed: 3,
            pixel: 17,
        }
    }

    #[test]
    fn every_batch_is_a_complete_stratified_set_in_every_dimension() {
        for kind in [SamplerKind::Jittered, SamplerKind::Regular] {
            let s = sampler(kind, 64, 4);
            let sets = [s.pixel_set(), s.dimension_set(dim::LENS)];
            for (which, set) in sets.iter().enumerate() {
                for b in set.chunks(4) {
                    // One point in each quarter of the square (the pixel set of the regular
                    // sampler: one in each quarter of the coarse 2×2 grid as well).
                    let mut cells: Vec<u32> = b
                        .iter()
                        .map(|p| (p.x * 2.0) as u32 + 2 * (p.y * 2.0) as u32)
                        .collect();
                    cells.sort();
                    assert_eq!(cells, vec![0, 1, 2, 3], "{kind:?} set {which}: {b:?}");
                }
            }
        }
    }

    #[test]
    fn one_batch_is_the_single_stratified_set_and_batches_differ() {
        for kind in [
            SamplerKind::Jittered,
            SamplerKind::Regular,
            SamplerKind::Random,
        ] {
            let one = sampler(kind, 16, 16);
            let mut rng = SampleRng::new(3, 17, dim::PIXEL);
            assert_eq!(one.pixel_set(), pattern(kind, 16, &mut rng));
        }
        let s = sampler(SamplerKind::Jittered, 16, 4);
        let set = s.dimension_set(dim::FIRST_FREE);
        assert_ne!(set[0..4], set[4..8], "batches draw fresh numbers");
    }

    /// Squares and their neighbours, up to `u32::MAX` (whose rounded f64 root, 65 536, squares
    /// past `u32::MAX`).
    #[test]
    fn is_square_holds_for_squares_and_not_their_neighbours_up_to_u32_max() {
        for r in [0u32, 1, 2, 3, 4, 15, 16, 1000, 46_341, 65_535] {
            let n = r * r;
            assert!(is_square(n), "{n}");
            if r > 1 {
                assert!(!is_square(n - 1) && !is_square(n + 1), "{n} ± 1");
            }
        }
        assert!(!is_square(u32::MAX) && !is_square(2) && !is_square(3));
    }

    #[test]
    fn regular_batches_reorder_the_full_grid() {
        let s = sampler(SamplerKind::Regular, 36, 4);
        let mut got = s.pixel_set();
        let mut rng = SampleRng::new(0, 0, 0);
        let mut want = pattern(SamplerKind::Regular, 36, &mut rng);
        let key = |p: &Vec2| (p.y.to_bits(), p.x.to_bits());
        got.sort_by_key(key);
        want.sort_by_key(key);
        assert_eq!(got, want);
    }
}
