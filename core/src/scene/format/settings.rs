//! Render settings: the scene file's `render` object, with the default batch and the degrees of
//! freedom of the variance it gives (docs/conventions.md#variance-of-the-mean).

use serde::Deserialize;

/// Render settings (the file's `render` object, after command-line overrides the settings a
/// [`Scene`](crate::scene::Scene) renders with); every field has a default.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SIDE)))]
    pub width: u32,
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SIDE)))]
    pub height: u32,
    /// Samples per pixel; a square for `regular` and `jittered`.
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SPP)))]
    pub spp: u32,
    pub sampler: SamplerKind,
    pub seed: u64,
    #[cfg_attr(feature = "schema", schemars(range(max = super::limits::MAX_DEPTH)))]
    pub max_depth: u32,
    /// Samples per independent batch: divides `spp`, a square for `regular` and `jittered`
    /// (absent: for the stratified samplers, the largest square that leaves at least 16
    /// batches, and at least 2×2 strata from 16 spp up when `spp` is a multiple of 4; else 1).
    /// A pixel's `spp` samples are `spp / batch` independent batches, each a complete
    /// stratified set in every sample dimension; the variance of the pixel mean is estimated
    /// from the batch means, which is honest for stratified sampling
    /// (docs/conventions.md#variance-of-the-mean).
    #[cfg_attr(feature = "schema", schemars(range(min = 1, max = super::limits::MAX_SPP)))]
    pub batch: Option<u32>,
}

impl Settings {
    /// Samples per batch: the file's `batch`, or [`Settings::auto_batch`].
    pub fn batch_size(&self) -> u32 {
        self.batch
            .unwrap_or_else(|| Self::auto_batch(self.sampler, self.spp))
    }

    /// The default batch of the stratified samplers: the largest square `b` dividing `spp`
    /// with `spp / b ≥ DEFAULT_MIN_BATCHES` (1024 spp: 16 batches of 8×8), and at least 2×2
    /// strata when `spp ≥ 16` is a multiple of 4 (16 spp: 4 batches of 2×2); 1 sample (every
    /// sample independent) for the random sampler and where neither applies.
    pub(crate) fn auto_batch(sampler: SamplerKind, spp: u32) -> u32 {
        if sampler == SamplerKind::Random {
            return 1;
        }
        let floor = if spp >= 16 && spp.is_multiple_of(4) {
            4
        } else {
            1
        };
        let largest = (1..=(spp / DEFAULT_MIN_BATCHES).isqrt())
            .rev()
            .map(|side| side * side)
            .find(|&b| spp.is_multiple_of(b))
            .unwrap_or(1);
        largest.max(floor)
    }

    /// Degrees of freedom of a pixel's variance-of-the-mean estimate: `batches − 1` from two
    /// batches up, else `spp − 1` (the samples' own variance; an overestimate for a stratified
    /// set, so a test that takes it at face value is conservative). Written into the EXR
    /// header as `snell:varianceDof`, so `snell diff` can use Student's t for each pixel.
    pub fn variance_dof(&self) -> u32 {
        let batches = self.batches();
        if batches >= 2 {
            batches - 1
        } else {
            self.spp.max(1) - 1
        }
    }

    /// Independent batches a pixel's samples make: `spp / batch`, the batch taken within
    /// `1..=spp`.
    pub fn batches(&self) -> u32 {
        let spp = self.spp.max(1);
        spp / self.batch_size().clamp(1, spp)
    }
}

/// Fewest batches the default batch leaves a pixel with (from 64 spp up; from 144 spp the batch
/// is larger than 2×2, where `spp` allows a larger square): 16 batches give the
/// variance 15 degrees of freedom, so `snell diff`'s per-pixel Student-t critical value on the
/// 15–30 degrees of freedom of one or two such images is 1.3–1.8× the normal one at the Šidák
/// level of a 64 × 64 image (7.0–9.6 against 5.36), while each batch keeps `spp / 16` samples
/// of stratification (issue 12: 1024 spp in 256 batches of 2×2 had 3.5× the RMSE of one
/// 32 × 32 set).
pub(crate) const DEFAULT_MIN_BATCHES: u32 = 16;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            width: 256,
            height: 256,
            spp: 16,
            sampler: SamplerKind::Jittered,
            seed: 0,
            max_depth: 8,
            batch: None,
        }
    }
}

/// Pixel sampling pattern (FCG 13.4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum SamplerKind {
    Regular,
    Random,
    Jittered,
}

impl SamplerKind {
    /// Whether the sampler needs a square sample count.
    pub(crate) fn is_stratified(self) -> bool {
        matches!(self, SamplerKind::Regular | SamplerKind::Jittered)
    }

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Regular => "regular",
            SamplerKind::Random => "random",
            SamplerKind::Jittered => "jittered",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default batch: the largest square leaving 16 batches, at least 2×2 strata from 16
    /// spp up for the stratified samplers; single samples below that and for the random
    /// sampler; a file's own batch wins.
    #[test]
    fn default_batch_is_the_largest_square_leaving_16_batches_and_at_least_2x2() {
        use SamplerKind::*;
        for (kind, spp, want) in [
            (Jittered, 16, 4),
            (Jittered, 64, 4),
            (Jittered, 128, 4),
            (Jittered, 256, 16),
            (Jittered, 1024, 64),
            (Jittered, 4096, 256),
            (Jittered, 400, 25),
            (Jittered, 144, 9),
            (Jittered, 225, 9),
            (Jittered, 81, 1),
            (Jittered, 169, 1),
            (Jittered, 196, 4),
            (Jittered, 1 << 20, 1 << 16),
            (Regular, 64, 4),
            (Regular, 1024, 64),
            (Jittered, 9, 1),
            (Jittered, 4, 1),
            (Jittered, 25, 1),
            (Random, 64, 1),
            (Random, 1024, 1),
        ] {
            let s = Settings {
                sampler: kind,
                spp,
                ..Settings::default()
            };
            assert_eq!(s.batch_size(), want, "{kind:?} at {spp} spp");
            assert!(spp.is_multiple_of(want));
        }
        // Beyond the format's limits it still ends, with a square that divides.
        assert_eq!(Settings::auto_batch(Jittered, u32::MAX), 1);
        assert_eq!(Settings::auto_batch(Jittered, 1 << 30), 1 << 26);
        let own = Settings {
            spp: 64,
            batch: Some(16),
            ..Settings::default()
        };
        assert_eq!(own.batch_size(), 16);
    }

    /// The variance's degrees of freedom: batches − 1, or spp − 1 for one batch.
    #[test]
    fn variance_dof_is_batches_minus_one_or_samples_minus_one() {
        let with = |spp, batch| Settings {
            spp,
            batch,
            ..Settings::default()
        };
        assert_eq!(with(1024, None).variance_dof(), 15);
        assert_eq!(with(64, None).variance_dof(), 15);
        assert_eq!(with(16, None).variance_dof(), 3);
        assert_eq!(with(64, Some(64)).variance_dof(), 63);
        assert_eq!(with(64, Some(1)).variance_dof(), 63);
        assert_eq!(with(1, None).variance_dof(), 0);
    }
}
