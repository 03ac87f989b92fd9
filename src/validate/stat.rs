//! The statistical tests the suite applies, in one place, so every case reports its verdict the
//! same way.
//!
//! Provisional home: these belong in `snell_oracle::stats` (issue 5), which was still being
//! written when the suite started. They are thin wrappers over `statrs` distributions; when the
//! oracle's versions land, these functions delegate to them.

use statrs::distribution::{Beta, Binomial, ContinuousCDF, DiscreteCDF, Normal, StudentsT};

/// Two-sided p-value of a standard-normal statistic: `2 Φ(−|z|)`.
pub fn normal_two_sided_p(z: f64) -> f64 {
    if !z.is_finite() {
        return if z.is_nan() { f64::NAN } else { 0.0 };
    }
    let n = Normal::standard();
    (2.0 * n.cdf(-z.abs())).min(1.0)
}

/// Two-sided p-value of a Student-t statistic with `df` degrees of freedom.
pub fn t_two_sided_p(t: f64, df: f64) -> f64 {
    if !t.is_finite() {
        return if t.is_nan() { f64::NAN } else { 0.0 };
    }
    let d = StudentsT::new(0.0, 1.0, df).expect("df > 0");
    (2.0 * d.cdf(-t.abs())).min(1.0)
}

/// Upper quantile `t_{df}(1 − q)`.
pub fn t_quantile_upper(q: f64, df: f64) -> f64 {
    StudentsT::new(0.0, 1.0, df)
        .expect("df > 0")
        .inverse_cdf(1.0 - q)
}

/// Exact two-sided binomial test of `k` successes in `n` trials against probability `p`, by
/// doubling the smaller tail: `min(1, 2 min(P(X ≤ k), P(X ≥ k)))` (Clopper–Pearson's
/// central convention; conservative).
pub fn binomial_two_sided_p(k: u64, n: u64, p: f64) -> f64 {
    let b = Binomial::new(p, n).expect("0 ≤ p ≤ 1");
    let lower = b.cdf(k);
    let upper = if k == 0 { 1.0 } else { b.sf(k - 1) };
    (2.0 * lower.min(upper)).min(1.0)
}

/// Clopper–Pearson interval for a binomial proportion at confidence `1 − a`:
/// `[B(a/2; k, n − k + 1), B(1 − a/2; k + 1, n − k)]` with `B` the beta quantile.
pub fn clopper_pearson(k: u64, n: u64, a: f64) -> (f64, f64) {
    let (kf, nf) = (k as f64, n as f64);
    let lo = if k == 0 {
        0.0
    } else {
        Beta::new(kf, nf - kf + 1.0).unwrap().inverse_cdf(a / 2.0)
    };
    let hi = if k == n {
        1.0
    } else {
        Beta::new(kf + 1.0, nf - kf).unwrap().inverse_cdf(1.0 - a / 2.0)
    };
    (lo, hi)
}

/// One-sample Kolmogorov–Smirnov test of `xs` against the uniform distribution on [0, 1]:
/// `D = sup |F_n − F|`, p-value from the asymptotic Kolmogorov distribution with Stephens'
/// small-sample correction `λ = (√n + 0.12 + 0.11/√n) D` (Numerical Recipes §14.3.3).
pub fn ks_uniform(xs: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    if v.is_empty() {
        return (0.0, 1.0);
    }
    let mut d = 0.0f64;
    for (i, &x) in v.iter().enumerate() {
        let x = x.clamp(0.0, 1.0);
        d = d.max((i as f64 + 1.0) / n - x).max(x - i as f64 / n);
    }
    let sn = n.sqrt();
    (d, kolmogorov_q((sn + 0.12 + 0.11 / sn) * d))
}

/// `Q_KS(λ) = 2 Σ_{j≥1} (−1)^{j−1} e^{−2 j² λ²}`.
fn kolmogorov_q(lambda: f64) -> f64 {
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for j in 1..=100 {
        let jf = j as f64;
        let term = (-2.0 * jf * jf * lambda * lambda).exp();
        sum += if j % 2 == 1 { term } else { -term };
        if term < 1e-16 {
            break;
        }
    }
    (2.0 * sum).clamp(0.0, 1.0)
}

/// Mean and standard error of the mean (`s/√n`, sample standard deviation `s`).
pub fn mean_se(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// Ordinary least squares `y = a + b x`: slope `b`, its standard error from the residuals,
/// intercept `a`, and the residual degrees of freedom `n − 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub slope: f64,
    pub slope_se: f64,
    pub intercept: f64,
    pub df: f64,
}

/// OLS fit (see [`Fit`]); needs at least three points.
pub fn ols(x: &[f64], y: &[f64]) -> Fit {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let df = n - 2.0;
    Fit {
        slope,
        slope_se: (sse / df / sxx).sqrt(),
        intercept,
        df,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_p_of_1_96_is_five_percent() {
        assert!((normal_two_sided_p(1.959964) - 0.05).abs() < 1e-6);
    }

    #[test]
    fn binomial_p_is_one_at_the_mode_and_small_far_away() {
        assert!(binomial_two_sided_p(50, 100, 0.5) > 0.9);
        assert!(binomial_two_sided_p(80, 100, 0.5) < 1e-6);
    }

    #[test]
    fn clopper_pearson_brackets_the_proportion() {
        let (lo, hi) = clopper_pearson(5, 100, 0.05);
        assert!(lo < 0.05 && hi > 0.05 && lo > 0.01 && hi < 0.12);
        assert_eq!(clopper_pearson(0, 50, 0.05).0, 0.0);
    }

    #[test]
    fn ks_accepts_a_regular_grid_and_rejects_a_cluster() {
        let grid: Vec<f64> = (0..100).map(|i| (i as f64 + 0.5) / 100.0).collect();
        assert!(ks_uniform(&grid).1 > 0.99);
        let cluster: Vec<f64> = (0..100).map(|i| i as f64 / 1000.0).collect();
        assert!(ks_uniform(&cluster).1 < 1e-10);
    }

    #[test]
    fn ols_recovers_an_exact_line() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = x.map(|v| 2.0 - 0.5 * v);
        let f = ols(&x, &y);
        assert!((f.slope + 0.5).abs() < 1e-12 && (f.intercept - 2.0).abs() < 1e-12);
    }
}
