//! `soft_shadows.sample_sets.decorrelated`: sample k of the light, lens, time and per-bounce
//! sets must be uncorrelated with sample k of the pixel set (FCG 13.4.2; catches `unshuffled`).

use crate::validate::case::{Case, test};
use crate::validate::stat;
use crate::validate::suite::Ctx;
use snell_core::sampling::{PixelSampler, dim};
use snell_core::scene::format::SamplerKind;

/// Decorrelation: for `P` pixels (jittered, 16 spp), the correlation `r` between coordinate
/// `a` of the pixel set and of dimension `d`'s set, for the lens, time and first two
/// per-bounce dimensions. Given the points, a uniformly random pairing has `E r = 0` and
/// `Var r = 1/(n − 1)` exactly, so `Z = Σr / √(P·D/(n − 1))` is standard normal (the
/// dimensions are independent permutations). Šidák over the two coordinates.
pub(super) fn decorrelated(ctx: &Ctx) -> Case {
    let pixels = ctx.pick(2000u64, 20000);
    let spp = 16u32;
    let dims = [dim::LENS, dim::TIME, dim::FIRST_FREE, dim::FIRST_FREE + 1];
    let mut sums = [0.0f64; 2];
    for pixel in 0..pixels {
        let s = PixelSampler {
            kind: SamplerKind::Jittered,
            spp,
            batch: spp,
            seed: ctx.seed,
            pixel,
        };
        let p = s.pixel_set();
        for &d in &dims {
            let q = s.dimension_set(d);
            for (axis, sum) in sums.iter_mut().enumerate() {
                let a: Vec<f64> = p.iter().map(|v| v[axis] as f64).collect();
                let b: Vec<f64> = q.iter().map(|v| v[axis] as f64).collect();
                *sum += stat::pearson(&a, &b);
            }
        }
    }
    let m = (pixels * dims.len() as u64) as f64;
    let se = (1.0 / (spp as f64 - 1.0) / m).sqrt();
    let zs = sums.map(|s| s / m / se);
    let k = if zs[0].abs() >= zs[1].abs() { 0 } else { 1 };
    let p_min = stat::normal_two_sided_p(zs[k]);
    let mut c = Case::custom(test::Z);
    c.oracle = 0.0;
    c.estimate = sums[k] / m;
    c.stderr = se;
    c.statistic = zs[k];
    c.p_value = 1.0 - (1.0 - p_min).powi(2);
    c.alpha = ctx.alpha;
    c.pass = c.p_value >= ctx.alpha;
    c.samples(pixels * spp as u64 * dims.len() as u64)
        .note(format!(
            "mean correlation pixel×{{lens,time,light,glossy}}, axis {k}; Šidák over 2"
        ))
}
