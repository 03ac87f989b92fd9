//! Sampling (FCG 13.4.1–13.4.2): sample patterns on the unit square, the Fisher–Yates shuffle
//! that decorrelates dimensions, and the seeding that makes every sample a pure function of
//! (seed, pixel, dimension) — hence renders independent of thread count and scheduling.
//!
//! Sampling functions take their random numbers (or an explicit generator) as arguments, so
//! oracles and tests can drive them.

mod patterns;
mod rng;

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
#[derive(Debug, Clone, Copy)]
pub struct PixelSampler {
    pub kind: SamplerKind,
    pub spp: u32,
    pub seed: u64,
    /// Linear pixel index `j · width + i`.
    pub pixel: u64,
}

impl PixelSampler {
    /// The pixel-position set: `spp` points in `[0, 1)²` by the chosen sampler.
    pub fn pixel_set(&self) -> Vec<Vec2> {
        let mut rng = SampleRng::new(self.seed, self.pixel, dim::PIXEL);
        pattern(self.kind, self.spp, &mut rng)
    }

    /// The set for dimension `d`: a jittered (or, for non-square counts, random) pattern,
    /// shuffled with Fisher–Yates so its k-th point is uncorrelated with the pixel set's k-th.
    pub fn dimension_set(&self, d: u32) -> Vec<Vec2> {
        let mut rng = SampleRng::new(self.seed, self.pixel, d);
        let kind = if is_square(self.spp) {
            SamplerKind::Jittered
        } else {
            SamplerKind::Random
        };
        let mut set = pattern(kind, self.spp, &mut rng);
        if crate::mutant::active(crate::mutant::Mutant::SharedShuffle) {
            // One permutation per pixel for every dimension: each set is still shuffled
            // against the pixel set, but sample k of two dimensions comes from one cell.
            shuffle(
                &mut set,
                &mut SampleRng::new(self.seed, self.pixel, u32::MAX),
            );
        } else if !crate::mutant::active(crate::mutant::Mutant::Unshuffled) {
            shuffle(&mut set, &mut rng);
        }
        set
    }
}

/// Whether `n` is a perfect square.
pub fn is_square(n: u32) -> bool {
    let r = (n as f64).sqrt().round() as u32;
    r * r == n
}
