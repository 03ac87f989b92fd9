//! The statistical tests the suite applies, in one place, so every case reports its verdict
//! the same way. Everything here delegates to `snell_oracle::stats` (statrs-backed, tested
//! there); this module only adapts the results to the suite's types.

use snell_oracle::stats;

/// Two-sided p-value of a standard-normal statistic: `2 Φ(−|z|)`.
pub(crate) fn normal_two_sided_p(z: f64) -> f64 {
    if z.is_infinite() {
        return 0.0;
    }
    stats::normal_two_sided_p(z)
}

/// Two-sided p-value of a Student-t statistic with `df` degrees of freedom.
pub(crate) fn t_two_sided_p(t: f64, df: f64) -> f64 {
    stats::t_two_sided_p(t, df)
}

/// Exact two-sided binomial test of `k` successes in `n` trials against probability `p`
/// (`binom.test`'s convention): the p-value.
pub(crate) fn binomial_two_sided_p(k: u64, n: u64, p: f64) -> f64 {
    stats::binomial_test(k, n, p).map_or(f64::NAN, |t| t.p_value)
}

/// Clopper–Pearson interval for a binomial proportion at confidence `1 − a`.
pub(crate) fn clopper_pearson(k: u64, n: u64, a: f64) -> (f64, f64) {
    stats::clopper_pearson(k, n, 1.0 - a).map_or((f64::NAN, f64::NAN), |i| (i.lower, i.upper))
}

/// One-sample Kolmogorov–Smirnov test of `xs` against Uniform(0, 1): `(D, p)`.
pub(crate) fn ks_uniform(xs: &[f64]) -> (f64, f64) {
    let v: Vec<f64> = xs.iter().map(|x| x.clamp(0.0, 1.0)).collect();
    stats::ks_uniform(&v).map_or((f64::NAN, f64::NAN), |t| (t.statistic, t.p_value))
}

/// Mean and standard error of the mean (`s/√n`, sample standard deviation `s`).
pub(crate) fn mean_se(xs: &[f64]) -> (f64, f64) {
    let m = stats::RunningMoments::from_slice(xs);
    (m.mean(), m.std_error().unwrap_or(f64::NAN))
}

/// Pearson correlation of the first coordinate of two equally long point lists.
pub(crate) fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adapters_agree_with_hand_values() {
        assert!((normal_two_sided_p(1.959964) - 0.05).abs() < 1e-6);
        assert!(binomial_two_sided_p(50, 100, 0.5) > 0.9);
        let (lo, hi) = clopper_pearson(5, 100, 0.05);
        assert!(lo < 0.05 && hi > 0.05);
        let (m, se) = mean_se(&[1.0, 2.0, 3.0]);
        assert!((m - 2.0).abs() < 1e-15 && (se - (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
    }
}
