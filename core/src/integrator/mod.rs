//! The Whitted-style recursive integrator of FCG ch. 4 and 13: direct light on diffuse
//! surfaces, mirror, glossy and dielectric recursion to `max_depth`, and the per-sample random
//! numbers it consumes.

mod optics;
mod whitted;

pub(crate) use optics::{beer, fresnel_exact, reflect, refract, schlick};
pub use whitted::{Integrator, glossy_direction};

use crate::sampling::{PixelSampler, dim};
use glam::Vec2;

/// The random numbers of one pixel sample: sample `k` of every dimension's shuffled set.
/// Sets are generated on first use and kept for the pixel's other samples.
pub struct SampleCtx<'a> {
    sampler: &'a PixelSampler,
    /// One buffer per dimension; an empty one does not hold this pixel's set yet (a set has
    /// `spp ≥ 1` points, and [`SampleCtx::reusing`] empties buffers from an earlier pixel).
    sets: Vec<Vec<Vec2>>,
    /// Index of the current sample within the pixel.
    pub k: usize,
    stride: u32,
    drew: bool,
}

/// Buffers of the dimension sets, passed from one pixel's [`SampleCtx`] to the next so that a
/// render allocates them once per rayon job (a few per band and thread), not once per pixel
/// and dimension.
#[derive(Debug, Default)]
pub(crate) struct SetBuffers(Vec<Vec<Vec2>>);

impl<'a> SampleCtx<'a> {
    /// `area_lights` is the number of lights that need their own dimension per bounce.
    pub fn new(sampler: &'a PixelSampler, area_lights: u32) -> Self {
        Self::reusing(sampler, area_lights, SetBuffers::default())
    }

    /// [`SampleCtx::new`] drawing its sets into `buffers`, emptied first (their allocations
    /// kept), so nothing of the pixel they came from is read.
    pub(crate) fn reusing(
        sampler: &'a PixelSampler,
        area_lights: u32,
        buffers: SetBuffers,
    ) -> Self {
        let mut sets = buffers.0;
        sets.iter_mut().for_each(Vec::clear);
        SampleCtx {
            sampler,
            sets,
            k: 0,
            stride: area_lights + 2,
            drew: false,
        }
    }

    /// The buffers, for the next pixel's [`SampleCtx::reusing`].
    pub(crate) fn into_buffers(self) -> SetBuffers {
        SetBuffers(self.sets)
    }

    /// Whether any sample so far drew a random number from a dimension set (a regular-sampler
    /// pixel that never did is deterministic: its variance is zero).
    pub(crate) fn drew(&self) -> bool {
        self.drew
    }

    /// Sample `k` of dimension `d`.
    #[inline]
    pub(crate) fn get(&mut self, d: u32) -> Vec2 {
        self.drew = true;
        match self.sets.get(d as usize) {
            Some(set) if !set.is_empty() => set[self.k],
            _ => self.draw(d),
        }
    }

    /// [`SampleCtx::get`] on the first use of dimension `d` in this pixel: draw its set first.
    #[cold]
    #[inline(never)]
    fn draw(&mut self, d: u32) -> Vec2 {
        let i = d as usize;
        if self.sets.len() <= i {
            self.sets.resize_with(i + 1, Vec::new);
        }
        let set = &mut self.sets[i];
        self.sampler.dimension_set_into(d, set);
        set[self.k]
    }

    /// Dimension of area light `l` at bounce `depth`.
    pub(crate) fn light_dim(&self, depth: u32, l: u32) -> u32 {
        dim::FIRST_FREE + depth * self.stride + l
    }

    /// Dimension of the glossy perturbation at bounce `depth`.
    pub(crate) fn glossy_dim(&self, depth: u32) -> u32 {
        dim::FIRST_FREE + depth * self.stride + self.stride - 2
    }

    /// Dimension of the stochastic reflect/refract choice at bounce `depth`.
    pub(crate) fn split_dim(&self, depth: u32) -> u32 {
        dim::FIRST_FREE + depth * self.stride + self.stride - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::format::SamplerKind;

    /// Every light at every bounce, every glossy perturbation and every split choice draws from
    /// its own dimension, none of them the pixel's, the lens's or the shutter's: sample k of two
    /// dimensions must be independent (FCG 13.4.2).
    #[test]
    fn every_decision_of_a_path_has_its_own_dimension() {
        let sampler = PixelSampler {
            kind: SamplerKind::Jittered,
            spp: 16,
            batch: 4,
            seed: 1,
            pixel: 2,
        };
        let lights = 3;
        let ctx = SampleCtx::new(&sampler, lights);
        let mut seen = vec![dim::PIXEL, dim::LENS, dim::TIME];
        for depth in 0..4 {
            for l in 0..lights {
                seen.push(ctx.light_dim(depth, l));
            }
            seen.push(ctx.glossy_dim(depth));
            seen.push(ctx.split_dim(depth));
        }
        let n = seen.len();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), n, "two decisions share a dimension");
    }
}
