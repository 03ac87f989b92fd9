//! `soft_shadows.sample_sets.decorrelated`: sample k of the pixel, lens, time and per-bounce
//! sets must be uncorrelated with sample k of every other set of the same path (FCG 13.4.2;
//! catches `unshuffled` and `shared-shuffle`).

use crate::validate::case::{Case, test};
use crate::validate::stat;
use crate::validate::suite::Ctx;
use snell_core::sampling::{PixelSampler, dim};
use snell_core::scene::format::SamplerKind;

/// Decorrelation of every pair of the dimensions that coexist in one path: the pixel set, the
/// lens, the time, and the per-bounce light, glossy and split sets of bounces 0 and 1 (one area
/// light, so `SampleCtx`'s stride is 3: dimensions 3–5 and 6–8). For `P` pixels (jittered,
/// 16 spp) and each pair `(d, e)` and axis, the mean correlation `r̄` between coordinate `a` of
/// sample k of `d` and of `e`. The non-pixel sets are independently shuffled, so given the
/// points every pair is a uniformly random pairing: `E r = 0`, `Var r = 1/(n − 1)` exactly, and
/// the pairs' correlations are uncorrelated (each involves an independent permutation), so
/// `Z = Σr / √(P/(n − 1))` is standard normal per pair and axis. Šidák over the pairs × 2 axes.
pub(super) fn decorrelated(ctx: &Ctx) -> Case {
    let pixels = ctx.pick(2000u64, 20000);
    let spp = 16u32;
    let dims: Vec<(u32, &str)> = vec![
        (dim::PIXEL, "pixel"),
        (dim::LENS, "lens"),
        (dim::TIME, "time"),
        (dim::FIRST_FREE, "light0"),
        (dim::FIRST_FREE + 1, "glossy0"),
        (dim::FIRST_FREE + 2, "split0"),
        (dim::FIRST_FREE + 3, "light1"),
        (dim::FIRST_FREE + 4, "glossy1"),
    ];
    let pairs: Vec<(usize, usize)> = (0..dims.len())
        .flat_map(|i| (i + 1..dims.len()).map(move |j| (i, j)))
        .collect();
    // sums[pair][axis]
    let mut sums = vec![[0.0f64; 2]; pairs.len()];
    for pixel in 0..pixels {
        let s = PixelSampler {
            kind: SamplerKind::Jittered,
            spp,
            seed: ctx.seed,
            pixel,
        };
        let sets: Vec<[Vec<f64>; 2]> = dims
            .iter()
            .map(|&(d, _)| {
                let q = if d == dim::PIXEL {
                    s.pixel_set()
                } else {
                    s.dimension_set(d)
                };
                [0, 1].map(|axis| q.iter().map(|v| v[axis] as f64).collect())
            })
            .collect();
        for (sum, &(i, j)) in sums.iter_mut().zip(&pairs) {
            for axis in 0..2 {
                sum[axis] += stat::pearson(&sets[i][axis], &sets[j][axis]);
            }
        }
    }
    let se = (1.0 / (spp as f64 - 1.0) / pixels as f64).sqrt();
    let (mut worst, mut z_worst, mut mean_worst) = (0usize, 0.0f64, 0.0f64);
    for (k, sum) in sums.iter().enumerate() {
        for sa in sum {
            let z = sa / pixels as f64 / se;
            if z.abs() > z_worst.abs() || z.is_nan() {
                (worst, z_worst, mean_worst) = (k, z, sa / pixels as f64);
            }
        }
    }
    let tests = 2 * pairs.len() as i32;
    let p_min = stat::normal_two_sided_p(z_worst);
    let (i, j) = pairs[worst];
    let mut c = Case::custom(test::Z);
    c.oracle = 0.0;
    c.estimate = mean_worst;
    c.stderr = se;
    c.statistic = z_worst;
    c.p_value = 1.0 - (1.0 - p_min).powi(tests);
    c.alpha = ctx.alpha;
    c.pass = c.p_value >= ctx.alpha;
    c.samples(pixels * spp as u64 * pairs.len() as u64)
        .note(format!(
            "mean correlation of {} pairs of {} dimensions, worst {}×{}; Šidák over {tests}",
            pairs.len(),
            dims.len(),
            dims[i].1,
            dims[j].1
        ))
}
