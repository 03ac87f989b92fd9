//! Binomial probabilities and the exact two-sided binomial test, sound for `n` up to 10⁷ and
//! beyond.
//!
//! # Probabilities
//! `ln P(X = k)` for `X ~ Binomial(n, p)` uses Loader's saddle-point form (C. Loader, "Fast and
//! accurate computation of binomial probabilities", 2000; the algorithm of R's `dbinom`):
//!
//! ```text
//! ln P(X = k) = δ(n) − δ(k) − δ(n−k) − D(k, np) − D(n−k, nq) − ½·ln(2π·k·(n−k)/n)
//! δ(m) = ln m! − (m + ½) ln m + m − ½ ln 2π          (Stirling's-series error)
//! D(x, μ) = x ln(x/μ) + μ − x                         (deviance, by a series when x ≈ μ)
//! ```
//!
//! which keeps ~15 significant digits where `ln C(n,k) + k ln p + (n−k) ln q` from `ln Γ` would
//! lose ~8 of them at n = 10⁷. Tail probabilities are sums of the pmf started at `k` and run
//! *away* from the mode with the ratio `P(k+1)/P(k) = (n−k)p/((k+1)q)` until terms drop below
//! 10⁻¹⁷ of the sum, so each tail costs `O(σ)` = `O(√(npq))` steps, not `O(n)`; a tail that
//! contains the mode is `1 −` the opposite tail.
//!
//! # Exact two-sided test
//! As R's `binom.test` (the "minimum likelihood" method): with `d = P(X = k)`,
//! `p-value = Σ_{i : P(X=i) ≤ d·(1 + 10⁻⁷)} P(X = i)`. The relative tolerance `1 + 10⁻⁷` is R's,
//! so that ties from rounding count. The pmf is unimodal, so the set on the far side of the
//! mode is a tail, found by bisection.
//!
//! Confidence intervals for a proportion are in [`super::interval`].

use super::error::{StatsError, probability};

/// `δ(m) = ln m! − (m + ½) ln m + m − ½ ln 2π` for integer `m ≥ 1` (Loader 2000).
fn stirling_error(m: f64) -> f64 {
    const S0: f64 = 1.0 / 12.0;
    const S1: f64 = 1.0 / 360.0;
    const S2: f64 = 1.0 / 1260.0;
    const S3: f64 = 1.0 / 1680.0;
    const S4: f64 = 1.0 / 1188.0;
    if m <= 15.0 {
        let half_ln_2pi = 0.5 * (2.0 * std::f64::consts::PI).ln();
        return statrs::function::gamma::ln_gamma(m + 1.0) - (m + 0.5) * m.ln() + m - half_ln_2pi;
    }
    let mm = m * m;
    if m > 500.0 {
        (S0 - S1 / mm) / m
    } else if m > 80.0 {
        (S0 - (S1 - S2 / mm) / mm) / m
    } else if m > 35.0 {
        (S0 - (S1 - (S2 - S3 / mm) / mm) / mm) / m
    } else {
        (S0 - (S1 - (S2 - (S3 - S4 / mm) / mm) / mm) / mm) / m
    }
}

/// Deviance term `D(x, μ) = x ln(x/μ) + μ − x`, by its series when `x ≈ μ` (Loader 2000).
fn deviance(x: f64, mu: f64) -> f64 {
    if (x - mu).abs() < 0.1 * (x + mu) {
        let mut v = (x - mu) / (x + mu);
        let mut s = (x - mu) * v;
        let mut ej = 2.0 * x * v;
        v *= v;
        for j in 1..1000 {
            ej *= v;
            let s1 = s + ej / f64::from(2 * j + 1);
            if s1 == s {
                return s1;
            }
            s = s1;
        }
        s
    } else {
        x * (x / mu).ln() + mu - x
    }
}

/// `ln P(X = k)` for `X ~ Binomial(n, p)` (Loader's algorithm; `−∞` for impossible `k`).
/// Like [`binomial_cdf`] and [`binomial_sf`], it expects `p ∈ [0, 1]` (NaN otherwise);
/// [`binomial_test`] validates its arguments.
pub fn binomial_ln_pmf(k: u64, n: u64, p: f64) -> f64 {
    if k > n {
        return f64::NEG_INFINITY;
    }
    let q = 1.0 - p;
    if p == 0.0 {
        return if k == 0 { 0.0 } else { f64::NEG_INFINITY };
    }
    if q == 0.0 {
        return if k == n { 0.0 } else { f64::NEG_INFINITY };
    }
    let (kf, nf) = (k as f64, n as f64);
    if k == 0 {
        return nf * (-p).ln_1p();
    }
    if k == n {
        return nf * p.ln();
    }
    let lc = stirling_error(nf)
        - stirling_error(kf)
        - stirling_error(nf - kf)
        - deviance(kf, nf * p)
        - deviance(nf - kf, nf * q);
    let lf = (2.0 * std::f64::consts::PI).ln() + kf.ln() + (-kf / nf).ln_1p();
    lc - 0.5 * lf
}

/// The (largest) mode `⌊(n+1)p⌋`, clamped to `n`.
fn mode(n: u64, p: f64) -> u64 {
    (((n as f64 + 1.0) * p).floor() as u64).min(n)
}

/// `Σ P(X = i)` from `i = k` stepping by `up ? +1 : −1` away from the mode.
fn tail_from(k: u64, n: u64, p: f64, up: bool) -> f64 {
    let q = 1.0 - p;
    let (nf, odds) = (n as f64, p / q);
    let (mut term, mut sum, mut i) = (1.0f64, 1.0f64, k);
    loop {
        if up {
            if i == n {
                break;
            }
            term *= (nf - i as f64) / (i as f64 + 1.0) * odds;
            i += 1;
        } else {
            if i == 0 {
                break;
            }
            term *= i as f64 / (nf - i as f64 + 1.0) / odds;
            i -= 1;
        }
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    (binomial_ln_pmf(k, n, p) + sum.ln()).exp()
}

/// `P(X ≤ k)` for `X ~ Binomial(n, p)`.
pub fn binomial_cdf(k: u64, n: u64, p: f64) -> f64 {
    if k >= n || p == 0.0 {
        return 1.0;
    }
    if p == 1.0 {
        return 0.0;
    }
    if k <= mode(n, p) {
        tail_from(k, n, p, false).min(1.0)
    } else {
        (1.0 - tail_from(k + 1, n, p, true)).max(0.0)
    }
}

/// `P(X ≥ k)` for `X ~ Binomial(n, p)`.
pub fn binomial_sf(k: u64, n: u64, p: f64) -> f64 {
    if k == 0 {
        return 1.0;
    }
    if k > n || p == 0.0 {
        return 0.0;
    }
    if p == 1.0 {
        return 1.0;
    }
    if k >= mode(n, p) {
        tail_from(k, n, p, true).min(1.0)
    } else {
        (1.0 - tail_from(k - 1, n, p, false)).max(0.0)
    }
}

/// The result of [`binomial_test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinomialTest {
    /// Observed successes `k` (R reports this as the test's statistic).
    pub statistic: f64,
    /// Trials `n`.
    pub trials: u64,
    /// Success probability under H₀.
    pub p_null: f64,
    /// `k/n`.
    pub estimate: f64,
    /// Signed standard score `(k − np)/√(np(1−p))`, for reports (not used for the p-value).
    pub z: f64,
    /// Exact two-sided p-value (R's `binom.test`).
    pub p_value: f64,
}

impl BinomialTest {
    /// `true` when H₀ is rejected at level `alpha` (`p_value < alpha`).
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }
}

/// Exact two-sided binomial test of `successes` in `trials` against success probability `p`.
///
/// Errors if `trials = 0`, `successes > trials` or `p ∉ [0, 1]`.
pub fn binomial_test(successes: u64, trials: u64, p: f64) -> Result<BinomialTest, StatsError> {
    check_counts(successes, trials)?;
    probability("p", p)?;
    let (k, n) = (successes, trials);
    let (kf, nf) = (k as f64, n as f64);
    let m = nf * p;
    let sd = (m * (1.0 - p)).sqrt();
    let z = if sd > 0.0 {
        (kf - m) / sd
    } else if kf == m {
        0.0
    } else {
        f64::INFINITY.copysign(kf - m)
    };
    let threshold = binomial_ln_pmf(k, n, p) + (1e-7f64).ln_1p();
    let p_value = if kf == m {
        1.0
    } else if kf < m {
        // Far side: i ∈ [⌈m⌉, n], where the pmf is non-increasing; smallest j with pmf ≤ d.
        let (mut lo, mut hi) = (m.ceil() as u64, n + 1);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if binomial_ln_pmf(mid, n, p) <= threshold {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        binomial_cdf(k, n, p) + if lo <= n { binomial_sf(lo, n, p) } else { 0.0 }
    } else {
        // Far side: i ∈ [0, ⌊m⌋], pmf non-decreasing; largest j with pmf ≤ d (count = j + 1).
        let (mut lo, mut hi) = (0u64, m.floor() as u64 + 1); // answer + 1 lies in [lo, hi]
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if binomial_ln_pmf(mid, n, p) <= threshold {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let below = if lo > 0 {
            binomial_cdf(lo - 1, n, p)
        } else {
            0.0
        };
        below + binomial_sf(k, n, p)
    };
    Ok(BinomialTest {
        statistic: kf,
        trials: n,
        p_null: p,
        estimate: kf / nf,
        z,
        p_value: p_value.min(1.0),
    })
}

/// Checks `1 ≤ trials` and `successes ≤ trials`.
pub(crate) fn check_counts(successes: u64, trials: u64) -> Result<(), StatsError> {
    if trials == 0 {
        return Err(StatsError::TooFew {
            what: "trials",
            needed: 1,
            got: 0,
        });
    }
    if successes > trials {
        return Err(StatsError::invalid(
            "successes",
            successes as f64,
            "must not exceed trials",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::interval::{clopper_pearson, wilson};
    use super::super::special::beta_reg;
    use super::*;

    /// Exact `C(n, k)` in u128 (n ≤ 100 fits).
    fn choose(n: u64, k: u64) -> u128 {
        (0..k).fold(1u128, |c, i| c * u128::from(n - i) / u128::from(i + 1))
    }

    /// Brute-force R `binom.test` p-value from exact binomial coefficients, O(n).
    fn brute_two_sided(k: u64, n: u64, p: f64) -> f64 {
        let pmf = |i: u64| choose(n, i) as f64 * p.powi(i as i32) * (1.0 - p).powi((n - i) as i32);
        let d = pmf(k) * (1.0 + 1e-7);
        (0..=n).map(pmf).filter(|&x| x <= d).sum::<f64>().min(1.0)
    }

    #[test]
    fn r_binom_test_reference_values() {
        // R 4.x: binom.test(7, 20, 0.5): p-value = 0.2632, 95 % CI 0.1539092 0.5921885.
        // Exactly: 2·Σ_{i≤7} C(20,i)/2²⁰ = 2·137980/1048576.
        let t = binomial_test(7, 20, 0.5).unwrap();
        assert!((t.p_value - 2.0 * 137_980.0 / 1_048_576.0).abs() < 1e-13);
        assert!((t.p_value - 0.2632).abs() < 5e-5);
        let ci = clopper_pearson(7, 20, 0.95).unwrap();
        assert!((ci.lower - 0.1539092).abs() < 5e-8 && (ci.upper - 0.5921885).abs() < 5e-8);
        // R's example (Mendel's peas): binom.test(c(682, 243), p = 3/4): p-value = 0.3825,
        // 95 % CI 0.7076683 0.7654066.
        let t = binomial_test(682, 925, 0.75).unwrap();
        assert!((t.p_value - 0.3825).abs() < 5e-5, "{}", t.p_value);
        let ci = clopper_pearson(682, 925, 0.95).unwrap();
        assert!((ci.lower - 0.7076683).abs() < 5e-8 && (ci.upper - 0.7654066).abs() < 5e-8);
    }

    #[test]
    fn two_sided_p_matches_brute_force_for_small_n() {
        for &(n, p) in &[(1u64, 0.3), (12, 0.5), (30, 0.3), (45, 0.77), (60, 0.05)] {
            for k in 0..=n {
                let fast = binomial_test(k, n, p).unwrap().p_value;
                let slow = brute_two_sided(k, n, p);
                assert!(
                    (fast - slow).abs() <= 1e-12 * slow.max(1e-300) + 1e-300,
                    "k {k} n {n} p {p}: {fast} vs {slow}"
                );
            }
        }
    }

    #[test]
    fn pmf_matches_exact_coefficients_and_tails_match_incomplete_beta() {
        for &(n, p) in &[(50u64, 0.2f64), (97, 0.61)] {
            for k in 0..=n {
                let exact = choose(n, k) as f64 * p.powi(k as i32) * (1.0 - p).powi((n - k) as i32);
                let got = binomial_ln_pmf(k, n, p).exp();
                assert!((got - exact).abs() <= 1e-13 * exact, "pmf({k}; {n}, {p})");
            }
        }
        // Second method: P(X ≥ k) = I_p(k, n − k + 1) (continued fraction vs. pmf sums). The
        // tolerance is the beta side's: its prefactor exp(ln Γ(n+1) − ln Γ(k) − ln Γ(n−k+1) …)
        // cancels terms of size ~n ln n, leaving ~1e-16·n ln n ≈ 3e-9 relative at n = 2e6.
        for &(n, p) in &[(1000u64, 0.3), (100_000, 0.5), (2_000_000, 0.01)] {
            let mean = n as f64 * p;
            let sd = (mean * (1.0 - p)).sqrt();
            for z in [-4.0, -1.0, 0.0, 0.5, 3.0, 6.0] {
                let k = (mean + z * sd).round() as u64;
                let sf = binomial_sf(k, n, p);
                let beta = beta_reg(k as f64, (n - k + 1) as f64, p);
                assert!(
                    (sf - beta).abs() <= 1e-8 * sf.min(1.0 - sf).max(1e-12),
                    "{n} {k}"
                );
                assert!((binomial_cdf(k - 1, n, p) + sf - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn ten_million_trials_agree_with_the_normal_limit() {
        // p = 1/2 makes the binomial symmetric; with continuity correction the normal tail
        // is then accurate to O(1/n) relative, far inside the 1e-4 used here.
        let n = 10_000_000u64;
        let sd = (n as f64 * 0.25).sqrt();
        for z in [3.0f64, 5.0] {
            let k = 5_000_000 + (z * sd).round() as u64;
            let zc = (k as f64 - 0.5 - 5e6) / sd;
            let normal = 0.5 * statrs::function::erf::erfc(zc / std::f64::consts::SQRT_2);
            let sf = binomial_sf(k, n, 0.5);
            assert!(
                ((sf - normal) / normal).abs() < 1e-4,
                "z {z}: {sf} vs {normal}"
            );
            let t = binomial_test(k, n, 0.5).unwrap();
            assert!(
                ((t.p_value - 2.0 * sf) / (2.0 * sf)).abs() < 1e-9,
                "symmetric p doubles"
            );
        }
        assert_eq!(binomial_test(5_000_000, n, 0.5).unwrap().p_value, 1.0);
        let ci = clopper_pearson(5_000_000, n, 0.99).unwrap();
        let w = wilson(5_000_000, n, 0.99).unwrap();
        // Both are ≈ 0.5 ± 2.5758·sd/n at this n.
        let half = 2.575829303548901 * sd / n as f64;
        assert!(
            ((ci.upper - 0.5) - half).abs() < 1e-3 * half
                && (ci.lower - (0.5 - half)).abs() < 1e-3 * half
        );
        assert!(((w.upper - 0.5) - half).abs() < 1e-3 * half);
    }
}
