//! z-tests of Monte Carlo estimates against exact oracle values: one estimate, or many pixels
//! (cells) pooled into two global statistics.
//!
//! # One estimate
//! `z = (estimate − oracle)/stderr`, two-sided `p = P(|Z| ≥ |z|) = erfc(|z|/√2)`.
//!
//! # Pooled over cells (Mitsuba 3's "z-test with variance images")
//! Given per-cell `(estimate_i, v_i = variance of estimate_i, oracle_i)` with `d_i = estimate_i −
//! oracle_i`, two statistics answer two different questions:
//!
//! * **bias** — a small *global* offset shared by all cells, invisible per pixel:
//!   `Z = Σ d_i / √(Σ v_i)`, standard normal under H₀ when the cells are independent (a sum of
//!   independent normals). With estimated variances it is referred to a t distribution with
//!   the Welch–Satterthwaite degrees of freedom `ν = (Σ v_i)² / Σ (v_i²/ν_i)` (Satterthwaite
//!   1946; Welch 1947), which is ∞ when every `v_i` is exact.
//! * **disagreement** — cells that are wrong in different directions:
//!   `X = Σ z_i²`, `χ²(k)` under H₀ with `k` the number of cells that contribute (Pearson's sum
//!   of squared standard scores; e.g. Press et al., *Numerical Recipes* 3rd ed. §14.3).
//!   When `v_i` is an *estimate* from `ν_i + 1` samples, `d_i/√v_i` is `t(ν_i)`, not normal, and
//!   `Σ t_i²` has mean `Σ ν_i/(ν_i − 2) > k`, which would make the test reject too often. So each
//!   `t_i` is first mapped to the normal score with the same two-sided tail probability,
//!   `z_i = Φ⁻¹(1 − p_t(t_i; ν_i)/2)`, which is exactly normal under H₀ for normal samples.
//!
//! # Zero variances
//! A cell with `v_i = 0` and `d_i = 0` carries no information and is skipped (it counts in
//! neither sum nor in `k`). A cell with `v_i = 0` and `d_i ≠ 0` is an infinite statistic: the
//! estimate claims certainty and disagrees with the oracle, so both statistics are `±∞` and both
//! p-values are 0. **Caution for Bernoulli-type samples** (coverage, visibility): a pixel whose
//! samples happen to be all 0 or all 1 has sample variance 0 even though its true variance is
//! not. For such estimators pass the *null* variance `oracle·(1 − oracle)/n` (exact under H₀,
//! with `dof = ∞`), not the sample variance.

use super::error::{StatsError, finite, finite_nonneg};
use super::moments::RunningMoments;
use super::special::{chi2_sf, normal_two_sided_p, normal_upper_quantile, t_two_sided_p};

/// The result of a one-sample z-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZTest {
    /// `z = (estimate − oracle)/stderr` (±∞ for a nonzero difference with zero stderr).
    pub statistic: f64,
    /// Two-sided p-value `erfc(|z|/√2)`.
    pub p_value: f64,
    /// `estimate − oracle`.
    pub difference: f64,
    /// The standard error used.
    pub std_error: f64,
}

impl ZTest {
    /// `true` when H₀ (estimate unbiased for the oracle value) is rejected at level `alpha`,
    /// i.e. `p_value < alpha`.
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }
}

/// One-sample two-sided z-test of `estimate` (with standard error `std_error`) against the
/// exact value `oracle`.
///
/// Zero `std_error`: a zero difference gives `z = 0, p = 1`; a nonzero one `z = ±∞, p = 0`.
/// Errors on non-finite input or a negative standard error.
pub fn z_test(estimate: f64, std_error: f64, oracle: f64) -> Result<ZTest, StatsError> {
    finite("estimate", estimate)?;
    finite("oracle", oracle)?;
    finite_nonneg("std_error", std_error)?;
    let difference = estimate - oracle;
    let statistic = standardise(difference, std_error);
    Ok(ZTest {
        statistic,
        p_value: normal_two_sided_p(statistic),
        difference,
        std_error,
    })
}

/// `d/s` with the zero-variance convention of this module: `0/0 = 0`, `d/0 = ±∞`.
fn standardise(d: f64, s: f64) -> f64 {
    if s > 0.0 {
        d / s
    } else if d == 0.0 {
        0.0
    } else {
        f64::INFINITY.copysign(d)
    }
}

/// One cell (pixel, bin) of a pooled z-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZCell {
    /// The Monte Carlo estimate.
    pub estimate: f64,
    /// Variance of `estimate` (for a sample mean: sample variance / n).
    pub variance_of_mean: f64,
    /// The exact value.
    pub oracle: f64,
    /// Degrees of freedom of `variance_of_mean`: `f64::INFINITY` when it is exact (known or
    /// null variance), `n − 1` when it is a sample variance of `n` samples.
    pub dof: f64,
}

impl ZCell {
    /// A cell whose variance is exact (`dof = ∞`).
    pub fn new(estimate: f64, variance_of_mean: f64, oracle: f64) -> Self {
        ZCell {
            estimate,
            variance_of_mean,
            oracle,
            dof: f64::INFINITY,
        }
    }

    /// The same cell with its variance estimated on `dof` degrees of freedom.
    pub fn with_dof(self, dof: f64) -> Self {
        ZCell { dof, ..self }
    }

    /// A cell from running moments of its samples: estimate = mean, variance = s²/n,
    /// `dof = n − 1`. `None` with fewer than two samples.
    pub fn from_moments(m: &RunningMoments, oracle: f64) -> Option<Self> {
        let v = m.variance_of_mean()?;
        Some(ZCell::new(m.mean(), v, oracle).with_dof((m.count() - 1) as f64))
    }
}

/// The result of [`pooled_z_test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PooledZTest {
    /// Bias statistic `Σ d_i / √(Σ v_i)`.
    pub bias_statistic: f64,
    /// Degrees of freedom of the bias statistic (Welch–Satterthwaite; ∞ for exact variances).
    pub bias_dof: f64,
    /// Two-sided p-value of the bias statistic.
    pub bias_p_value: f64,
    /// Disagreement statistic `Σ z_i²`.
    pub chi2_statistic: f64,
    /// Its degrees of freedom: the number of contributing cells.
    pub chi2_dof: usize,
    /// Upper-tail χ² p-value of the disagreement statistic.
    pub chi2_p_value: f64,
    /// All cells given.
    pub cells: usize,
    /// Cells skipped because both variance and difference are zero.
    pub skipped_cells: usize,
    /// Cells with zero variance and a nonzero difference (each makes both statistics infinite).
    pub infinite_cells: usize,
    /// Index of the cell with the largest `|z_i|` (`None` if no cell contributes).
    pub worst_cell: Option<usize>,
    /// That cell's (normal-equivalent) score `z_i`.
    pub worst_z: f64,
}

impl PooledZTest {
    /// One p-value for the pair, by Bonferroni over the two statistics:
    /// `min(1, 2·min(p_bias, p_chi2))` (valid whatever their dependence).
    pub fn p_value(&self) -> f64 {
        (2.0 * self.bias_p_value.min(self.chi2_p_value)).min(1.0)
    }

    /// `true` when the combined [`p_value`](Self::p_value) is below `alpha`.
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value() < alpha
    }
}

/// Pooled z-test over many cells: the bias statistic and the χ² disagreement statistic
/// described in the [module docs](self), with the zero-variance rules stated there.
///
/// Errors if `cells` is empty or a cell has a non-finite estimate/oracle, a negative or
/// non-finite variance, or `dof ≤ 0`.
pub fn pooled_z_test(cells: &[ZCell]) -> Result<PooledZTest, StatsError> {
    if cells.is_empty() {
        return Err(StatsError::TooFew {
            what: "cells",
            needed: 1,
            got: 0,
        });
    }
    let (mut sum_d, mut sum_v, mut sum_v2_over_dof) = (0.0, 0.0, 0.0);
    let (mut chi2, mut k, mut skipped, mut infinite) = (0.0, 0usize, 0usize, 0usize);
    let (mut worst_cell, mut worst_z) = (None, 0.0f64);
    for (i, c) in cells.iter().enumerate() {
        finite(&format!("cells[{i}].estimate"), c.estimate)?;
        finite(&format!("cells[{i}].oracle"), c.oracle)?;
        finite_nonneg(&format!("cells[{i}].variance_of_mean"), c.variance_of_mean)?;
        if c.dof.is_nan() || c.dof <= 0.0 {
            return Err(StatsError::invalid(
                format!("cells[{i}].dof"),
                c.dof,
                "must be > 0 (use f64::INFINITY for an exact variance)",
            ));
        }
        let d = c.estimate - c.oracle;
        let v = c.variance_of_mean;
        if v == 0.0 && d == 0.0 {
            skipped += 1;
            continue;
        }
        sum_d += d;
        sum_v += v;
        if c.dof.is_finite() {
            sum_v2_over_dof += v * v / c.dof;
        }
        let t = standardise(d, v.sqrt());
        let z = if t.is_infinite() {
            infinite += 1;
            t
        } else if c.dof.is_infinite() {
            t
        } else {
            // Normal score with the same two-sided tail as t(dof).
            normal_upper_quantile(0.5 * t_two_sided_p(t, c.dof)).copysign(t)
        };
        chi2 += z * z;
        k += 1;
        if worst_cell.is_none() || z.abs() > worst_z.abs() {
            worst_cell = Some(i);
            worst_z = z;
        }
    }
    let (bias_statistic, bias_dof, bias_p_value, chi2_p_value);
    if infinite > 0 {
        bias_statistic = if sum_d == 0.0 {
            f64::INFINITY
        } else {
            f64::INFINITY.copysign(sum_d)
        };
        bias_dof = f64::INFINITY;
        bias_p_value = 0.0;
        chi2 = f64::INFINITY;
        chi2_p_value = 0.0;
    } else if k == 0 {
        (bias_statistic, bias_dof, bias_p_value, chi2_p_value) = (0.0, f64::INFINITY, 1.0, 1.0);
    } else {
        bias_statistic = sum_d / sum_v.sqrt();
        bias_dof = if sum_v2_over_dof > 0.0 {
            sum_v * sum_v / sum_v2_over_dof
        } else {
            f64::INFINITY
        };
        bias_p_value = t_two_sided_p(bias_statistic, bias_dof);
        chi2_p_value = chi2_sf(chi2, k as f64);
    }
    Ok(PooledZTest {
        bias_statistic,
        bias_dof,
        bias_p_value,
        chi2_statistic: chi2,
        chi2_dof: k,
        chi2_p_value,
        cells: cells.len(),
        skipped_cells: skipped,
        infinite_cells: infinite,
        worst_cell,
        worst_z,
    })
}

#[cfg(test)]
mod tests {
    use super::super::ks::ks_uniform;
    use super::*;

    /// splitmix64 (Steele, Lea, Flood 2014): a tiny fixed-seed generator for the tests.
    struct SplitMix(u64);
    impl SplitMix {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        /// Uniform in [0, 1) with 53 random bits.
        fn uniform(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
        }
        /// Standard normal by Box–Muller.
        fn normal(&mut self) -> f64 {
            let u1 = 1.0 - self.uniform();
            let u2 = self.uniform();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        }
    }

    /// Level of the KS test used to check p-value uniformity: with a fixed seed the outcome is
    /// deterministic; were the seed random, a correct implementation would fail with
    /// probability 1e-3 (the KS test's size).
    const UNIFORMITY_ALPHA: f64 = 1e-3;

    #[test]
    fn one_sample_hand_values() {
        // z = (10.3 − 10)/0.1 = 3; two-sided p = 2Φ(−3) = 0.0026997960632601866 (R: 2*pnorm(-3)).
        let z = z_test(10.3, 0.1, 10.0).unwrap();
        assert!((z.statistic - 3.0).abs() < 1e-12);
        assert!((z.p_value - 0.0026997960632601866).abs() < 1e-12);
        assert!(z.rejects(0.01) && !z.rejects(0.001));
        let z = z_test(9.9, 0.05, 10.0).unwrap();
        assert!((z.statistic + 2.0).abs() < 1e-12);
        assert!((z.p_value - 0.04550026389635842).abs() < 1e-11);
    }

    #[test]
    fn zero_stderr_is_certain_agreement_or_certain_disagreement() {
        let same = z_test(0.5, 0.0, 0.5).unwrap();
        assert_eq!((same.statistic, same.p_value), (0.0, 1.0));
        let off = z_test(0.5, 0.0, 0.4).unwrap();
        assert_eq!((off.statistic, off.p_value), (f64::INFINITY, 0.0));
        assert!(z_test(f64::NAN, 1.0, 0.0).is_err());
        assert!(z_test(1.0, -1.0, 0.0).is_err());
    }

    #[test]
    fn pooled_hand_example() {
        // d = (+1, −1, +2) with v = (1, 1, 4): bias Σd/√Σv = 2/√6, χ² = 1 + 1 + 1 = 3 on 3 dof.
        let cells = [
            ZCell::new(1.0, 1.0, 0.0),
            ZCell::new(-1.0, 1.0, 0.0),
            ZCell::new(2.0, 4.0, 0.0),
        ];
        let r = pooled_z_test(&cells).unwrap();
        assert!((r.bias_statistic - 2.0 / 6f64.sqrt()).abs() < 1e-14);
        assert!((r.bias_p_value - normal_two_sided_p(2.0 / 6f64.sqrt())).abs() < 1e-14);
        // R: 2*pnorm(-2/sqrt(6)) = 0.4142161782425251.
        assert!((r.bias_p_value - 0.4142161782425251).abs() < 1e-10);
        assert!((r.chi2_statistic - 3.0).abs() < 1e-14);
        assert_eq!(r.chi2_dof, 3);
        // pchisq(3, 3, lower = FALSE) = 0.3916251762710877.
        assert!((r.chi2_p_value - 0.3916251762710877).abs() < 1e-10);
        assert_eq!(r.bias_dof, f64::INFINITY);
    }

    #[test]
    fn pooled_zero_variance_rules() {
        let ok = ZCell::new(1.0, 1.0, 0.0);
        let silent = ZCell::new(0.3, 0.0, 0.3);
        let r = pooled_z_test(&[ok, silent]).unwrap();
        assert_eq!((r.skipped_cells, r.chi2_dof, r.infinite_cells), (1, 1, 0));
        assert!((r.chi2_statistic - 1.0).abs() < 1e-15);
        let wrong = ZCell::new(0.3, 0.0, 0.2);
        let r = pooled_z_test(&[ok, silent, wrong]).unwrap();
        assert_eq!(r.infinite_cells, 1);
        assert_eq!(
            (r.bias_p_value, r.chi2_p_value, r.p_value()),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(r.worst_cell, Some(2));
        let all_silent = pooled_z_test(&[silent, silent]).unwrap();
        assert_eq!((all_silent.p_value(), all_silent.chi2_dof), (1.0, 0));
        assert!(pooled_z_test(&[]).is_err());
        assert!(pooled_z_test(&[ok.with_dof(0.0)]).is_err());
    }

    #[test]
    fn bias_statistic_sees_a_small_global_offset_the_per_cell_scores_do_not() {
        // 10 000 cells, each off by 0.05 standard errors: per cell invisible, pooled Z = 5.
        let cells: Vec<ZCell> = (0..10_000).map(|_| ZCell::new(0.05, 1.0, 0.0)).collect();
        let r = pooled_z_test(&cells).unwrap();
        assert!((r.bias_statistic - 5.0).abs() < 1e-9);
        assert!(r.bias_p_value < 1e-6);
        assert!(
            r.chi2_p_value > 0.5,
            "Σz² = 25 on 10 000 dof is unremarkable"
        );
    }

    #[test]
    fn studentised_cells_shift_to_normal_scores() {
        // t = 2.5706 on 5 dof has two-sided p = 0.05, so its normal score is 1.95996.
        let c = ZCell::new(2.570582, 1.0, 0.0).with_dof(5.0);
        let r = pooled_z_test(&[c]).unwrap();
        assert!((r.worst_z - 1.959964).abs() < 2e-5, "{}", r.worst_z);
        assert!((r.bias_dof - 5.0).abs() < 1e-12);
        assert!((r.bias_p_value - 0.05).abs() < 1e-6);
    }

    #[test]
    fn null_p_values_of_pooled_test_with_sample_variances_are_uniform() {
        // 400 replicates × 50 cells × 8 samples of N(μ_i, 1): sample variances on 7 dof.
        let mut rng = SplitMix(0x5EED_0001);
        let (mut p_bias, mut p_chi2) = (Vec::new(), Vec::new());
        for _ in 0..400 {
            let cells: Vec<ZCell> = (0..50)
                .map(|i| {
                    let mu = i as f64 * 0.1;
                    let mut m = RunningMoments::new();
                    m.extend((0..8).map(|_| mu + rng.normal()));
                    ZCell::from_moments(&m, mu).unwrap()
                })
                .collect();
            let r = pooled_z_test(&cells).unwrap();
            p_bias.push(r.bias_p_value);
            p_chi2.push(r.chi2_p_value);
        }
        let kb = ks_uniform(&p_bias).unwrap();
        let kc = ks_uniform(&p_chi2).unwrap();
        assert!(
            kb.p_value > UNIFORMITY_ALPHA,
            "bias p-values not uniform: {kb:?}"
        );
        assert!(
            kc.p_value > UNIFORMITY_ALPHA,
            "chi2 p-values not uniform: {kc:?}"
        );
    }

    #[test]
    fn naive_sum_of_t_squared_would_not_be_uniform() {
        // The second method behind the t→z mapping: treating t(3) scores as normal inflates Σz²
        // (E t² = 3 for ν = 3), and KS sees it; the mapped version above does not.
        let mut rng = SplitMix(0x5EED_0002);
        let mut naive = Vec::new();
        for _ in 0..200 {
            let mut chi2 = 0.0;
            for _ in 0..50 {
                let mut m = RunningMoments::new();
                m.extend((0..4).map(|_| rng.normal()));
                let t = m.mean() / m.std_error().unwrap();
                chi2 += t * t;
            }
            naive.push(chi2_sf(chi2, 50.0));
        }
        assert!(ks_uniform(&naive).unwrap().p_value < UNIFORMITY_ALPHA);
    }

    #[test]
    fn null_p_values_of_one_sample_z_test_are_uniform() {
        let mut rng = SplitMix(0x5EED_0003);
        let ps: Vec<f64> = (0..2000)
            .map(|_| z_test(3.0 + 0.2 * rng.normal(), 0.2, 3.0).unwrap().p_value)
            .collect();
        let ks = ks_uniform(&ps).unwrap();
        assert!(ks.p_value > UNIFORMITY_ALPHA, "{ks:?}");
    }
}
