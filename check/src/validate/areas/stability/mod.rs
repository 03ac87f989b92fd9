//! Area `stability`: numerical stability through the tracer's real code paths.
//!
//! - [`stress`]: total internal reflection at the critical angle ± a few ulps, Fresnel
//!   reflectance as cos θ → 0, rays nearly tangent to spheres seen from far away, instances with
//!   extreme non-uniform scale, and scale invariance of a whole render by a pooled z-test;
//! - [`inputs`]: CSG of coincident and abutting solids and degenerate geometry;
//! - [`scale`]: the same scene at scales 1e-3 … 1e4 renders the same image, and no render path
//!   produces a NaN or infinite sample.

pub(crate) mod inputs;
pub(crate) mod scale;
pub(crate) mod stress;

use crate::validate::suite::CaseDef;

pub(crate) fn cases() -> Vec<CaseDef> {
    [stress::cases(), inputs::cases(), scale::cases()].concat()
}
