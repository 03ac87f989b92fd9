//! Seeding: a PCG32 generator (O'Neill 2014; `rand_pcg::Pcg32`, whose stream is fixed by its
//! algorithm, unlike `StdRng`) per (seed, pixel, dimension).

use rand::Rng;
use rand_pcg::Pcg32;

/// SplitMix64's increment, 2^64 / φ (Steele et al. 2014).
const GOLDEN_GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64 (Steele, Lea and Flood 2014, "Fast splittable pseudorandom number generators"):
/// the output for state `z`, i.e. `z + γ` through the bijective 64-bit finaliser. The one copy
/// in snell: the sample seeding here, the validation suite's case seeds and the stability
/// area's ray generator all use it.
#[inline]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(GOLDEN_GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The SplitMix64 sequence from a seed: the state advances by γ and each output is
/// [`splitmix64`] of the state before (for test inputs; the renderer samples with [`SampleRng`]).
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        let z = splitmix64(self.0);
        self.0 = self.0.wrapping_add(GOLDEN_GAMMA);
        z
    }

    /// Uniform in `[0, 1)` from the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }
}

/// The generator of one (seed, pixel, dimension): both the state and the stream come from
/// hashes of all three. PCG streams that share a state but differ in increment are correlated
/// (O'Neill 2014, §4.3.2, and measured here: the validation suite's stochastic Beer slab was
/// over-dispersed when only the stream depended on the dimension), so the dimension is mixed
/// into the state too.
#[derive(Debug, Clone)]
pub struct SampleRng(Pcg32);

impl SampleRng {
    pub fn new(seed: u64, pixel: u64, dimension: u32) -> Self {
        let key = splitmix64(splitmix64(seed) ^ pixel.wrapping_mul(0xd1b5_4a32_d192_ed03));
        let state = splitmix64(key ^ splitmix64(0x2545_f491_4f6c_dd1d ^ dimension as u64));
        let stream = splitmix64(key ^ (dimension as u64) << 32 ^ 0x5851_f42d_4c95_7f2d);
        SampleRng(Pcg32::new(state, stream))
    }

    /// Uniform in `[0, 1)`.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        uniform_f32(self.0.next_u32())
    }

    /// Uniform integer in `0..n` (Lemire's nearly divisionless method, unbiased).
    pub(crate) fn below(&mut self, n: u32) -> u32 {
        assert!(n > 0);
        loop {
            let m = self.0.next_u32() as u64 * n as u64;
            let low = m as u32;
            if low >= n || low >= n.wrapping_neg() % n {
                return (m >> 32) as u32;
            }
        }
    }
}

/// The 24 high bits of `x` as a float in `[0, 1)`: exact, and never 1.
#[inline]
pub fn uniform_f32(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_key_gives_same_stream_and_other_keys_differ() {
        let mut r1 = SampleRng::new(7, 42, 1);
        let mut r2 = SampleRng::new(7, 42, 1);
        let s1: Vec<f32> = (0..8).map(|_| r1.next_f32()).collect();
        let s2: Vec<f32> = (0..8).map(|_| r2.next_f32()).collect();
        assert_eq!(s1, s2);
        for (seed, px, d) in [(8, 42, 1), (7, 43, 1), (7, 42, 2)] {
            let mut r = SampleRng::new(seed, px, d);
            let s: Vec<f32> = (0..8).map(|_| r.next_f32()).collect();
            assert_ne!(s, s1);
        }
    }

    #[test]
    fn splitmix64_matches_the_reference_sequence_from_seed_zero() {
        // The first outputs of Vigna's splitmix64.c seeded with 0.
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(g.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(g.next_u64(), 0x06c4_5d18_8009_454f);
        assert_eq!(splitmix64(0), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn uniform_f32_covers_zero_and_stays_below_one() {
        assert_eq!(uniform_f32(0), 0.0);
        assert!(uniform_f32(u32::MAX) < 1.0);
    }

    #[test]
    fn below_stays_in_range_and_hits_every_value() {
        let mut r = SampleRng::new(1, 2, 3);
        let mut seen = [false; 7];
        for _ in 0..1000 {
            let k = r.below(7);
            seen[k as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}
