//! The edge-profile test (`profile_chi2`): the residuals `render − expected` of the tested
//! pixels, binned by expected value, must have mean zero in *every* bin.
//!
//! A pooled mean cannot see an error that moves some pixels up and others down by the same
//! amount: a wider pixel filter (Mitsuba's Gaussian instead of the box) blurs a silhouette, so
//! pixels mostly covered (expected near 0) brighten and pixels mostly uncovered (near 1)
//! darken, and the pooled mean barely moves. Binned by expected value, the two sides separate:
//! each bin's mean residual is tested on its own and the bins are combined by χ².
//!
//! Statistics: the pixels of independent replicates (independent sample streams) are
//! independent, so within a bin the spread of the residuals estimates the variance of their
//! mean whatever the sampler does inside a pixel (stratified samples are not iid, but pixels
//! are). Each bin's `t = mean / se` with `n − 1` degrees of freedom is converted to the normal
//! score of the same two-sided p (so the combination is exact for Student-t bins, not only
//! asymptotically), and `X = Σ z²` is χ² with `bins` degrees of freedom under the null.

use crate::validate::case::Case;
use crate::validate::stat;
use snell_oracle::stats::{chi2_sf, normal_upper_quantile};

/// The report's test name.
pub(crate) const PROFILE_CHI2: &str = "profile_chi2";

/// Bins by expected value. A blur moves the two halves of an edge's profile in opposite
/// directions; four equal-count bins separate them (and the two tails from the middle) while
/// keeping ≥ 170 pixels per bin in the smallest exported case (the ellipse: 230 edge pixels
/// × 3 replicates), so each bin's t has ≥ 169 degrees of freedom.
pub(crate) const PROFILE_BINS: usize = 4;

/// Fewest pixels per bin for the test to run at all (below this a bin's variance estimate is
/// too rough for the χ² combination to be worth reporting).
pub(crate) const MIN_PER_BIN: usize = 20;

/// The normal score of one bin's residuals: `sign(t) · Φ⁻¹(1 − p/2)` for the two-sided
/// Student-t p of `t = mean / se` with `n − 1` degrees of freedom.
fn bin_z(d: &[f64]) -> f64 {
    let (m, se) = stat::mean_se(d);
    if se == 0.0 {
        // Every residual equal: zero is a pass, anything else an infinite deviation.
        return if m == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let t = m / se;
    let p = stat::t_two_sided_p(t, (d.len() - 1) as f64);
    if p <= 0.0 {
        return f64::INFINITY;
    }
    normal_upper_quantile(p / 2.0).max(0.0).copysign(t)
}

/// The profile test over the residuals `d[k] = render − expected` of pixels whose expected
/// values are `want[k]`, at level `alpha`.
pub(crate) fn profile_test(d: &[f64], want: &[f64], alpha: f64) -> Case {
    assert_eq!(d.len(), want.len());
    let mut order: Vec<usize> = (0..d.len()).collect();
    // Equal-count bins by expected value; ties keep pixel order, so the bins are deterministic.
    order.sort_by(|&a, &b| want[a].total_cmp(&want[b]).then(a.cmp(&b)));
    let n = d.len();
    if n < PROFILE_BINS * MIN_PER_BIN {
        let mut c = Case::custom(PROFILE_CHI2).note(format!(
            "{n} pixels: fewer than {MIN_PER_BIN} per bin over {PROFILE_BINS} bins"
        ));
        c.alpha = alpha;
        return c;
    }
    let zs: Vec<f64> = (0..PROFILE_BINS)
        .map(|b| {
            let idx = &order[b * n / PROFILE_BINS..(b + 1) * n / PROFILE_BINS];
            bin_z(&idx.iter().map(|&k| d[k]).collect::<Vec<_>>())
        })
        .collect();
    let x: f64 = zs.iter().map(|z| z * z).sum();
    let k = PROFILE_BINS as f64;
    let p = if x.is_finite() { chi2_sf(x, k) } else { 0.0 };
    let mut c = Case::custom(PROFILE_CHI2).samples(n as u64).note(format!(
        "bin z (expected value low → high): {}",
        zs.iter()
            .map(|z| format!("{z:+.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    ));
    c.oracle = k;
    c.estimate = x;
    c.stderr = (2.0 * k).sqrt();
    c.statistic = x;
    c.p_value = p;
    c.alpha = alpha;
    c.pass = p >= alpha && x.is_finite();
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed stream of uniforms (the tracer's SplitMix64), so the tests are deterministic.
    fn uniforms(seed: u64, n: usize) -> Vec<f64> {
        let mut g = snell_core::sampling::SplitMix64::new(seed);
        (0..n).map(|_| g.next_f64()).collect()
    }

    #[test]
    fn unbiased_residuals_pass_and_give_roughly_uniform_p_values() {
        // 200 null data sets of 800 pixels: the rejection count at α = 0.05 is Binomial(200,
        // 0.05) = 10 ± 3.1; more than 25 (5 sd) would mean the combination is miscalibrated.
        let mut rejected = 0;
        for s in 0..200 {
            let u = uniforms(s, 1600);
            let want: Vec<f64> = u[..800].to_vec();
            let d: Vec<f64> = u[800..].iter().map(|v| v - 0.5).collect();
            let c = profile_test(&d, &want, 0.05);
            rejected += usize::from(!c.pass);
        }
        assert!(rejected <= 25, "{rejected} of 200 rejected at α = 0.05");
        assert!(rejected >= 1, "never rejects: the test has no size");
    }

    #[test]
    fn a_blur_that_cancels_in_the_pooled_mean_fails_the_profile() {
        // Residual +0.05 below expected 0.5 and −0.05 above: pooled mean exactly 0.
        let u = uniforms(7, 1600);
        let want: Vec<f64> = u[..800].to_vec();
        let d: Vec<f64> = want
            .iter()
            .zip(&u[800..])
            .map(|(w, v)| (v - 0.5) * 0.1 + if *w < 0.5 { 0.05 } else { -0.05 })
            .collect();
        let (pooled, _) = stat::mean_se(&d);
        assert!(pooled.abs() < 0.01);
        let c = profile_test(&d, &want, 1e-4);
        assert!(!c.pass && c.p_value < 1e-10, "{c:?}");
    }

    #[test]
    fn too_few_pixels_is_a_failure_with_the_reason() {
        let c = profile_test(&[0.0; 10], &[0.5; 10], 0.01);
        assert!(!c.pass && c.note.contains("fewer than"));
    }
}
