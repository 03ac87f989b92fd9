//! Student's one-sample t-test and Welch's two-sample t-test.
//!
//! * One sample (Student 1908): `t = (x̄ − μ₀)/(s/√n)` on `ν = n − 1` degrees of freedom.
//! * Welch (1947): `t = (x̄₁ − x̄₂)/√(s₁²/n₁ + s₂²/n₂)` on the Welch–Satterthwaite
//!   `ν = (s₁²/n₁ + s₂²/n₂)² / ((s₁²/n₁)²/(n₁−1) + (s₂²/n₂)²/(n₂−1))`, which does not assume
//!   equal variances.
//!
//! Two-sided `p = P(|T_ν| ≥ |t|) = I_{ν/(ν+t²)}(ν/2, 1/2)` (see [`super::special`]). Use these
//! rather than a z-test when the standard error is estimated from few samples (`n ≲ 30`).
//! Zero standard error follows the crate convention: zero difference → `t = 0, p = 1`, nonzero
//! → `t = ±∞, p = 0`.

use super::error::{StatsError, finite};
use super::moments::RunningMoments;
use super::special::t_two_sided_p;

/// The result of a t-test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TTest {
    /// The t statistic.
    pub statistic: f64,
    /// Degrees of freedom (fractional for Welch).
    pub dof: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// `x̄ − μ₀` (one sample) or `x̄₁ − x̄₂` (Welch).
    pub difference: f64,
    /// Standard error of `difference`.
    pub std_error: f64,
}

impl TTest {
    /// `true` when H₀ (equal means) is rejected at level `alpha` (`p_value < alpha`).
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }
}

fn moments_of(what: &'static str, samples: &[f64]) -> Result<RunningMoments, StatsError> {
    for (i, &x) in samples.iter().enumerate() {
        finite(&format!("{what}[{i}]"), x)?;
    }
    let m = RunningMoments::from_slice(samples);
    if m.count() < 2 {
        return Err(StatsError::TooFew {
            what: "samples",
            needed: 2,
            got: samples.len(),
        });
    }
    Ok(m)
}

fn finish(difference: f64, std_error: f64, dof: f64) -> TTest {
    let statistic = if std_error > 0.0 {
        difference / std_error
    } else if difference == 0.0 {
        0.0
    } else {
        f64::INFINITY.copysign(difference)
    };
    TTest {
        statistic,
        dof,
        p_value: t_two_sided_p(statistic, dof),
        difference,
        std_error,
    }
}

/// One-sample two-sided t-test of the mean of `samples` against `mu0`.
/// Errors with fewer than two samples or any non-finite value.
pub fn t_test_one_sample(samples: &[f64], mu0: f64) -> Result<TTest, StatsError> {
    let m = moments_of("samples", samples)?;
    t_test_from_moments(&m, mu0)
}

/// One-sample t-test from accumulated moments (at least two samples).
pub fn t_test_from_moments(m: &RunningMoments, mu0: f64) -> Result<TTest, StatsError> {
    finite("mu0", mu0)?;
    let se = m.std_error().ok_or(StatsError::TooFew {
        what: "samples",
        needed: 2,
        got: m.count() as usize,
    })?;
    Ok(finish(m.mean() - mu0, se, (m.count() - 1) as f64))
}

/// Welch's two-sided two-sample t-test of equal means. Errors if either sample has fewer than
/// two values or a non-finite one.
pub fn welch_t_test(a: &[f64], b: &[f64]) -> Result<TTest, StatsError> {
    let (ma, mb) = (moments_of("a", a)?, moments_of("b", b)?);
    welch_t_test_from_moments(&ma, &mb)
}

/// Welch's test from accumulated moments. If both variances are zero the degrees of freedom
/// are taken as `n₁ + n₂ − 2` (only the zero-variance convention decides the p-value then).
pub fn welch_t_test_from_moments(
    a: &RunningMoments,
    b: &RunningMoments,
) -> Result<TTest, StatsError> {
    let too_few = |m: &RunningMoments| StatsError::TooFew {
        what: "samples",
        needed: 2,
        got: m.count() as usize,
    };
    let va = a.variance_of_mean().ok_or_else(|| too_few(a))?;
    let vb = b.variance_of_mean().ok_or_else(|| too_few(b))?;
    let (na, nb) = (a.count() as f64, b.count() as f64);
    let v = va + vb;
    let dof = if v > 0.0 {
        v * v / (va * va / (na - 1.0) + vb * vb / (nb - 1.0))
    } else {
        na + nb - 2.0
    };
    Ok(finish(a.mean() - b.mean(), v.sqrt(), dof))
}

#[cfg(test)]
mod tests {
    use super::*;

    // R's `sleep` data set (Cushny & Peebles 1905), extra hours of sleep per patient.
    const GROUP1: [f64; 10] = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0];
    const GROUP2: [f64; 10] = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4];

    #[test]
    fn welch_matches_r_on_the_sleep_data() {
        // R: t.test(extra ~ group, data = sleep) → t = -1.8608, df = 17.776, p-value = 0.07939.
        let t = welch_t_test(&GROUP1, &GROUP2).unwrap();
        assert!((t.statistic + 1.8608).abs() < 5e-5, "{t:?}");
        assert!((t.dof - 17.776).abs() < 5e-4);
        assert!((t.p_value - 0.07939).abs() < 5e-6);
        assert!((t.difference + 1.58).abs() < 1e-12);
    }

    #[test]
    fn one_sample_matches_r_on_the_paired_sleep_differences() {
        // R: t.test(extra ~ group, data = sleep, paired = TRUE), i.e. a one-sample test of the
        // differences: t = -4.0621, df = 9, p-value = 0.002833.
        let d: Vec<f64> = GROUP1.iter().zip(GROUP2).map(|(a, b)| a - b).collect();
        let t = t_test_one_sample(&d, 0.0).unwrap();
        assert!((t.statistic + 4.0621).abs() < 5e-5, "{t:?}");
        assert_eq!(t.dof, 9.0);
        assert!((t.p_value - 0.002833).abs() < 5e-7);
        assert!(t.rejects(0.01) && !t.rejects(0.001));
    }

    #[test]
    fn welch_with_equal_sizes_and_variances_has_the_pooled_statistic() {
        // With n₁ = n₂ and s₁ = s₂ Welch's t equals Student's pooled t and ν = 2n − 2.
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [3.0, 4.0, 5.0, 6.0];
        let t = welch_t_test(&a, &b).unwrap();
        // s² = 5/3 each, pooled se = √(2·(5/3)/4) = √(5/6).
        assert!((t.statistic + 2.0 / (5.0f64 / 6.0).sqrt()).abs() < 1e-13);
        assert!((t.dof - 6.0).abs() < 1e-12);
    }

    #[test]
    fn constant_samples_and_bad_input() {
        let same = t_test_one_sample(&[2.0, 2.0, 2.0], 2.0).unwrap();
        assert_eq!((same.statistic, same.p_value), (0.0, 1.0));
        let off = t_test_one_sample(&[2.0, 2.0, 2.0], 1.0).unwrap();
        assert_eq!((off.statistic, off.p_value), (f64::INFINITY, 0.0));
        let w = welch_t_test(&[1.0, 1.0], &[1.0, 1.0, 1.0]).unwrap();
        assert_eq!((w.p_value, w.dof), (1.0, 3.0));
        assert!(t_test_one_sample(&[1.0], 0.0).is_err());
        assert!(t_test_one_sample(&[1.0, f64::NAN], 0.0).is_err());
        assert!(welch_t_test(&[1.0, 2.0], &[3.0]).is_err());
    }
}
