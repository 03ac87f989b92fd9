//! Statistical diff of two Monte Carlo renders, from their variance-of-the-mean channels.
//!
//! Model: each pixel value is an independent, unbiased estimate with the variance its channel
//! states. In snell renders this holds across pixels because every pixel draws from its own
//! random streams, seeded by (seed, pixel, dimension), and pixels share no samples (box
//! filter). REF and TEST must come from different seeds (or different renderers).
//!
//! - Per value (pixel × channel): `d = t − r`, `v = var_r + var_t`, `z = d / √v`.
//! - **Pooled bias test**: `Z = Σd / √(Σv)`, over all values, and per channel. The sum is
//!   unweighted on purpose: inverse-variance weights would correlate with `d` (a dark,
//!   low-variance sample mean is also a low one) and bias the test. With independent pixels,
//!   `Var(Σd) = Σv`, so `Z` is standard normal under H0 by the CLT; a uniform loss of a
//!   fraction `f` shifts it by about `f·Σr/√(Σv)`, which grows like √(pixels) — a bias far
//!   below any one pixel's noise is found.
//! - **Max-|z| test** for local differences: the largest `|z|` against a Šidák-corrected
//!   two-sided threshold, so that the whole image has false-alarm rate `MAX_Z_ALPHA`. A
//!   variance estimated from `B` batches has `B − 1` degrees of freedom (the EXR's
//!   `snell:varianceDof`), and `d/√v` is then Student-like, not normal. So each `z` is
//!   referred to Student's t on the Welch–Satterthwaite degrees of freedom of `v`,
//!   `ν = v² / (var_r²/ν_r + var_t²/ν_t)` (Welch 1947; Satterthwaite 1946), and reported and
//!   tested as its *normal equivalent* `Φ⁻¹(1 − p/2)` for `p = P(|T_ν| ≥ |z|)`, so one
//!   critical value serves every pixel. An image that states no degrees of freedom (another
//!   renderer's) counts as having many: its term drops out of `ν`; with neither stating any,
//!   `z` is taken as normal. Calibration (`max_z_calibration` in tests/diff.rs, 128 honest
//!   re-renders of tests/scenes/soft_shadow_64.json at 64 and at 256 spp against a 1024-spp
//!   reference, all in 16 default batches): referred to t, no Šidák p below 0.05 (smallest
//!   0.09–0.12, so the test is conservative); taken as normal, 81 and 44 of 128 below 0.05.
//! - `χ²/dof = mean(z²)` (of the raw `z`) is reported, not tested: with estimated variances
//!   `z` is only approximately normal (Student-like tails from a few batches per pixel, and
//!   the floor below), so a χ² test of many thousand values would be decided by those
//!   approximations, not by the images. snell's variance channels are unbiased for every sampler
//!   (docs/conventions.md#variance-of-the-mean), which is what the pooled test needs; a render
//!   made in one batch of a stratified sampler overstates it, making the tests conservative.
//!
//! Zero variance: a value with `v = 0` is exact in both images as far as they say (a constant
//! background, say). If `|d| ≤ ZERO_VARIANCE_TOLERANCE·max(|r|, |t|, 1e-30)` it is skipped;
//! otherwise it is an unexplained difference and fails the diff by itself. Such values are
//! counted and excluded from `Z` and from the max-|z| test.
//!
//! TEST's variance floor: a per-pixel sample variance from few samples is itself very noisy,
//! and small exactly when the samples missed a rare bright feature — the same event that
//! makes `d` large — so `z` computed with it has heavy tails (at 64 spp, max |z| over a
//! 160×120 image reached 8.5 on honest re-renders). REF's variance, from many more samples,
//! predicts TEST's at every pixel once scaled by the global ratio `k = Σvar_t / Σvar_r`
//! (≈ spp_ref / spp_test); we use `var_t ← max(var_t, k·var_r)`, which keeps any genuinely
//! larger TEST variance and only ever makes the tests more conservative. Where the floor is
//! taken, `v = (1 + k)·var_r` is REF's one estimate, on REF's degrees of freedom (`k` is a
//! ratio of sums over the whole image, known far better than any one pixel's variance). The
//! floor is kept with Student's t: TEST's own variance on its own degrees of freedom, without
//! the floor, put 108 of the 128 Šidák p-values at 64 spp below 0.05, some below 0.0005
//! (batches of 2×2 strata give discrete batch means, far from the normal the t assumes); 8 of
//! 128 at 256 spp.
//!
//! If TEST has no variance channels it is treated as exact (`var_t = 0`): right for a converged
//! or deterministic image, too strict for a noisy one — the report says which was used.
//! The normal tail, its quantile and the Šidák level come from `snell_oracle::stats`, the same
//! statistics library the validation suite uses.

use super::DiffImage;
use serde::Serialize;
use snell_oracle::stats::special::t_two_sided_p;
use snell_oracle::stats::{FamilyBudget, normal_two_sided_p, normal_upper_quantile};

/// Family-wise false-alarm rate of the pooled bias tests (overall + R, G, B; Bonferroni over
/// the four, each two-sided). 1e-3 keeps `fixtures check` over dozens of scenes quiet (about one
/// false alarm per thousand diffs) while a 2 % loss on 64×64 at 64 spp still gives |Z| ≫ 4.
pub(crate) const POOLED_ALPHA: f64 = 1e-3;
/// Number of pooled tests sharing `POOLED_ALPHA`.
pub(crate) const POOLED_TESTS: usize = 4;
/// Family-wise false-alarm rate of the max-|z| test, Šidák-corrected over all tested values.
pub(crate) const MAX_Z_ALPHA: f64 = 1e-3;
/// Degrees of freedom above which `z` is taken as normal: Student's t on 10⁴ differs from the
/// normal by under 0.1 % at the Šidák levels of any image (`(z³ + z)/(4ν)`, A&S 26.7.5), and
/// its p-value's continued fraction needs `O(√ν)` terms, which a hostile `snell:varianceDof`
/// of 2³¹ would make a CPU trap.
pub(crate) const MAX_STUDENT_DOF: f64 = 1e4;
/// Relative size of a difference that a zero-variance value may have and still match
/// (f32 rounding of equal estimates).
pub(crate) const ZERO_VARIANCE_TOLERANCE: f64 = 1e-6;

/// All figures of the statistical diff.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StatsReport {
    /// Whether TEST's own variance channels were used (otherwise TEST is taken as exact).
    pub(crate) test_variance_used: bool,
    /// Values (pixel × channel) in the tests.
    pub(crate) values: u64,
    /// Values with zero variance that matched and were skipped.
    pub(crate) zero_variance_matched: u64,
    /// Values with zero variance and a real difference (each one fails the diff).
    pub(crate) zero_variance_mismatched: u64,
    /// Pooled bias test over all channels.
    pub pooled_z: f64,
    pub(crate) pooled_p: f64,
    /// Per channel R, G, B.
    pub(crate) pooled_z_rgb: [f64; 3],
    pub(crate) pooled_p_rgb: [f64; 3],
    /// |Z| above which a pooled test fails.
    pub pooled_critical: f64,
    /// Mean difference per value and its standard error; `relative_bias` = mean diff / mean ref.
    pub(crate) mean_diff: f64,
    pub(crate) mean_diff_stderr: f64,
    pub relative_bias: f64,
    /// The largest normal-equivalent |z| (the raw |z| where `z` is taken as normal).
    pub max_abs_z: f64,
    /// That value's raw `d/√v` and the degrees of freedom it was referred to (`None`: normal).
    pub(crate) max_z_raw: f64,
    pub(crate) max_z_dof: Option<f64>,
    pub(crate) max_z_at: (usize, usize, String),
    /// Šidák-adjusted p-value of the largest |z|.
    pub(crate) max_z_p: f64,
    pub max_z_critical: f64,
    pub(crate) chi2_per_dof: f64,
    /// Values whose normal-equivalent |z| is > 3 and > 5.
    pub(crate) over_3_sigma: u64,
    pub(crate) over_5_sigma: u64,
    pub pass_pooled: bool,
    pub pass_max_z: bool,
    pub(crate) pass: bool,
}

/// Two-sided p-value of a standard normal statistic, `P(|Z| ≥ |z|)`.
fn two_sided_p(z: f64) -> f64 {
    normal_two_sided_p(z).min(1.0)
}

/// The |z| that a two-sided test at level `alpha` rejects above.
fn two_sided_critical(alpha: f64) -> f64 {
    normal_upper_quantile(alpha / 2.0)
}

/// Šidák per-test level for `m ≥ 1` tests sharing the family level `alpha`.
fn sidak_level(alpha: f64, m: u64) -> f64 {
    FamilyBudget::new(alpha, m.max(1) as usize).map_or(alpha, |b| b.sidak())
}

/// Welch–Satterthwaite degrees of freedom of `v = var_r + var_t` whose parts have `dof_r` and
/// `dof_t` degrees of freedom (`None`: many, so the part drops out). `None` when neither part
/// states any, or `v = 0`.
pub(crate) fn welch_dof(
    var_r: f64,
    dof_r: Option<f64>,
    var_t: f64,
    dof_t: Option<f64>,
) -> Option<f64> {
    let v = var_r + var_t;
    let term = |var: f64, dof: Option<f64>| dof.map(|d| var * var / d.max(1.0));
    match (term(var_r, dof_r), term(var_t, dof_t)) {
        (None, None) => None,
        (a, b) => {
            let den = a.unwrap_or(0.0) + b.unwrap_or(0.0);
            (v > 0.0 && den > 0.0).then(|| v * v / den)
        }
    }
}

/// The normal-equivalent `|z|` of a Student-t statistic on `dof` degrees of freedom: the
/// `|z|` with the same two-sided p-value, `Φ⁻¹(1 − p/2)`. `None`, or more than
/// [`MAX_STUDENT_DOF`], leaves `|z|` as is (normal); so does a p-value below f64's range (|t|
/// far beyond any critical value), keeping the raw `|z|`, which can only be larger.
pub(crate) fn normal_equivalent(z: f64, dof: Option<f64>) -> f64 {
    match dof.filter(|&nu| nu <= MAX_STUDENT_DOF) {
        None => z.abs(),
        Some(nu) => {
            let p = t_two_sided_p(z, nu);
            if p > 0.0 && p.is_finite() {
                normal_upper_quantile(0.5 * p.min(1.0)).min(z.abs())
            } else {
                z.abs()
            }
        }
    }
}

/// `Σ var_t / Σ var_r` over values where both are finite and positive: how much noisier TEST
/// is than REF overall (≈ spp_ref / spp_test for two renders of one scene).
pub(crate) fn variance_ratio(var_r: &[[f32; 3]], var_t: &[[f32; 3]]) -> f64 {
    let (mut sr, mut st) = (0.0f64, 0.0f64);
    for (r, t) in var_r.iter().flatten().zip(var_t.iter().flatten()) {
        if *r > 0.0 && *t > 0.0 && r.is_finite() && t.is_finite() {
            sr += *r as f64;
            st += *t as f64;
        }
    }
    if sr > 0.0 { st / sr } else { 0.0 }
}

/// The statistical diff. `None` if REF has no variance channels.
pub(crate) fn statistical(reference: &DiffImage, test: &DiffImage) -> Option<StatsReport> {
    let var_r = reference.variance.as_ref()?;
    let var_t = test.variance.as_ref();
    let k = var_t.map_or(0.0, |vt| variance_ratio(var_r, vt));
    let dof_r = reference.variance_dof.map(f64::from);
    let dof_t = test.variance_dof.map(f64::from);
    let names = ["R", "G", "B"];
    let (mut sd, mut sv) = ([0.0f64; 3], [0.0f64; 3]);
    let (mut sum_r, mut sum_z2) = (0.0f64, 0.0f64);
    let (mut values, mut zmatch, mut zmismatch, mut over3, mut over5) = (0u64, 0, 0, 0, 0);
    let (mut max_z, mut max_at) = (0.0f64, (0usize, 0usize, 0usize));
    let (mut max_raw, mut max_dof) = (0.0f64, None);
    for i in 0..reference.pixels() {
        for c in 0..3 {
            let r = reference.rgb[i][c] as f64;
            let t = test.rgb[i][c] as f64;
            if !t.is_finite() {
                continue; // counted and failed by the caller
            }
            let vr = var_r[i][c].max(0.0) as f64;
            // TEST's variance and its degrees of freedom: its own, or the floor `k·var_r`
            // with REF's (module doc).
            let (vt, floored) = match var_t {
                None => (0.0, false),
                Some(vt) => {
                    let own = vt[i][c].max(0.0) as f64;
                    if own >= k * vr {
                        (own, false)
                    } else {
                        (k * vr, true)
                    }
                }
            };
            let v = vr + vt;
            let d = t - r;
            if v <= 0.0 || !v.is_finite() {
                if d.abs() <= ZERO_VARIANCE_TOLERANCE * r.abs().max(t.abs()).max(1e-30) {
                    zmatch += 1;
                } else {
                    zmismatch += 1;
                }
                continue;
            }
            let z = d / v.sqrt();
            values += 1;
            sd[c] += d;
            sv[c] += v;
            sum_r += r;
            sum_z2 += z * z;
            // The normal equivalent is at most |z|, so it is only needed where |z| could
            // count or set a new maximum.
            if z.abs() > 3.0 || z.abs() > max_z {
                // Floored, `v = (1 + k)·var_r` is REF's one estimate, on REF's dof.
                let dof = if floored {
                    dof_r
                } else {
                    welch_dof(vr, dof_r, vt, dof_t)
                };
                let ze = normal_equivalent(z, dof);
                over3 += (ze > 3.0) as u64;
                over5 += (ze > 5.0) as u64;
                if ze > max_z {
                    // A raw |z| kept by `normal_equivalent` (normal, or p below f64's range)
                    // was not referred to t.
                    let referred = dof.filter(|_| ze < z.abs());
                    (max_z, max_raw, max_dof) = (ze, z, referred);
                    max_at = (i % reference.width, i / reference.width, c);
                }
            }
        }
    }
    let z_of = |d: f64, v: f64| if v > 0.0 { d / v.sqrt() } else { 0.0 };
    let (d_all, v_all) = (sd.iter().sum::<f64>(), sv.iter().sum::<f64>());
    let pooled_z = z_of(d_all, v_all);
    let pooled_z_rgb = [0, 1, 2].map(|c| z_of(sd[c], sv[c]));
    let pooled_critical = two_sided_critical(POOLED_ALPHA / POOLED_TESTS as f64);
    let pass_pooled = pooled_z.abs() <= pooled_critical
        && pooled_z_rgb.iter().all(|z| z.abs() <= pooled_critical);
    let max_z_critical = two_sided_critical(sidak_level(MAX_Z_ALPHA, values));
    let p_max = two_sided_p(max_z);
    let max_z_p = -(values as f64 * (-p_max).ln_1p()).exp_m1();
    let pass_max_z = max_z <= max_z_critical;
    let n = values.max(1) as f64;
    let mean_diff = d_all / n;
    Some(StatsReport {
        test_variance_used: var_t.is_some(),
        values,
        zero_variance_matched: zmatch,
        zero_variance_mismatched: zmismatch,
        pooled_z,
        pooled_p: two_sided_p(pooled_z),
        pooled_z_rgb,
        pooled_p_rgb: pooled_z_rgb.map(two_sided_p),
        pooled_critical,
        mean_diff,
        mean_diff_stderr: v_all.sqrt() / n,
        relative_bias: if sum_r != 0.0 { d_all / sum_r } else { 0.0 },
        max_abs_z: max_z,
        max_z_raw: max_raw,
        max_z_dof: max_dof,
        max_z_at: (max_at.0, max_at.1, names[max_at.2].to_string()),
        max_z_p: max_z_p.clamp(0.0, 1.0),
        max_z_critical,
        chi2_per_dof: sum_z2 / n,
        over_3_sigma: over3,
        over_5_sigma: over5,
        pass_pooled,
        pass_max_z,
        pass: pass_pooled && pass_max_z && zmismatch == 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_values_match_tables() {
        assert!((two_sided_critical(0.05) - 1.959_964).abs() < 1e-5);
        assert!((two_sided_critical(1e-3) - 3.290_527).abs() < 1e-5);
        assert!((two_sided_p(1.959_964) - 0.05).abs() < 1e-6);
        // Šidák for one test is the level itself; for many, close to Bonferroni.
        assert!((sidak_level(1e-3, 1) - 1e-3).abs() < 1e-15);
        let s = sidak_level(1e-3, 10_000);
        assert!((s / 1e-7 - 1.0).abs() < 1e-3, "{s}");
    }

    /// Welch–Satterthwaite by hand: equal parts on ν each give 2ν; a part without degrees of
    /// freedom drops out; neither stating any is `None` (normal).
    #[test]
    fn welch_dof_matches_hand_values() {
        assert_eq!(welch_dof(1.0, Some(15.0), 1.0, Some(15.0)), Some(30.0));
        // (1 + 3)² / (1/15 + 9/5) = 16 / (28/15) = 60/7.
        let nu = welch_dof(1.0, Some(15.0), 3.0, Some(5.0)).unwrap();
        assert!((nu - 60.0 / 7.0).abs() < 1e-12, "{nu}");
        // Only TEST states ν: (1 + 1)² / (1/15) = 60.
        assert_eq!(welch_dof(1.0, None, 1.0, Some(15.0)), Some(60.0));
        assert_eq!(welch_dof(1.0, None, 1.0, None), None);
        assert_eq!(welch_dof(0.0, Some(3.0), 0.0, Some(3.0)), None);
    }

    /// Two pixels (grey, so each is three equal values), variances REF 1 and 1, TEST 1.5 and
    /// 0.5, so `k = 1`; TEST's second pixel is floored to 1. `gap` is added to TEST's pixel
    /// `at`.
    fn pair(at: usize, gap: f32, dof_r: Option<u32>, dof_t: Option<u32>) -> StatsReport {
        use crate::diff::SourceKind;
        let image = |rgb: [f32; 2], var: [f32; 2], dof| DiffImage {
            width: 2,
            height: 1,
            layout: vec!["R".into(), "G".into(), "B".into()],
            rgb: rgb.iter().map(|&v| [v; 3]).collect(),
            alpha: None,
            variance: Some(var.iter().map(|&v| [v; 3]).collect()),
            variance_dof: dof,
            srgb8: None,
            kind: SourceKind::Exr,
            ignored_channels: vec![],
        };
        let mut t = [10.0f32; 2];
        t[at] += gap;
        statistical(
            &image([10.0; 2], [1.0; 2], dof_r),
            &image(t, [1.5, 0.5], dof_t),
        )
        .unwrap()
    }

    /// Where TEST's own variance is used, `z` is referred to the Welch–Satterthwaite dof of
    /// both parts; where it is floored, `v = (1 + k)·var_r` is one estimate on REF's dof, not
    /// two independent ones; beyond `MAX_STUDENT_DOF`, and without dof, `z` is normal.
    #[test]
    fn each_value_is_referred_to_the_dof_of_its_variance() {
        // Own: (1 + 1.5)² / (1/15 + 1.5²/15) = 6.25 · 15 / 3.25.
        let own = pair(0, 10.0, Some(15), Some(15));
        let nu = own.max_z_dof.unwrap();
        assert!((nu - 6.25 * 15.0 / 3.25).abs() < 1e-9, "{nu}");
        assert_eq!(own.max_z_raw, 10.0 / 2.5f64.sqrt());
        assert!((own.max_abs_z - normal_equivalent(own.max_z_raw, Some(nu))).abs() < 1e-12);
        // Floored: REF's 15, whatever TEST states.
        let floored = pair(1, 8.0, Some(15), Some(40));
        assert_eq!(floored.max_z_dof, Some(15.0));
        assert_eq!(floored.max_z_raw, 8.0 / 2.0f64.sqrt());
        // Normal: no dof, or too many to matter.
        for (r, t) in [(None, None), (Some(100_000), Some(100_000))] {
            let n = pair(1, 8.0, r, t);
            assert_eq!((n.max_z_dof, n.max_abs_z), (None, 8.0 / 2.0f64.sqrt()));
        }
        // Referred to t, the same gap is a smaller normal equivalent.
        assert!(floored.max_abs_z < 8.0 / 2.0f64.sqrt());
    }

    /// The normal equivalent of t keeps its p-value: t = 2.131 on 15 dof is the two-sided 5 %
    /// point (Student's table), so its equivalent is 1.960; many dof is the identity; it never
    /// exceeds |t|, and an astronomically large t stays finite.
    #[test]
    fn normal_equivalent_matches_the_t_table() {
        let ze = normal_equivalent(2.131_449_5, Some(15.0));
        assert!((ze - 1.959_964).abs() < 1e-4, "{ze}");
        let ze = normal_equivalent(-4.072_8, Some(15.0)); // two-sided 0.1 % point
        assert!((ze - 3.290_527).abs() < 1e-3, "{ze}");
        assert_eq!(normal_equivalent(-2.5, None), 2.5);
        // Increasing in |t|, and in ν toward |t| itself.
        let grid = [0.0, 0.5, 1.0, 3.0, 8.0, 40.0, 1e3];
        for w in grid.windows(2) {
            assert!(normal_equivalent(w[0], Some(4.0)) < normal_equivalent(w[1], Some(4.0)));
        }
        for nu in [3.0, 15.0, 60.0, 1e3] {
            let (a, b) = (
                normal_equivalent(5.0, Some(nu)),
                normal_equivalent(5.0, Some(4.0 * nu)),
            );
            assert!(a < b && b < 5.0, "{nu}: {a} {b}");
        }
        let huge = normal_equivalent(1e200, Some(15.0));
        assert!(huge.is_finite() && huge > 10.0, "{huge}");
    }
}
