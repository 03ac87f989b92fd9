//! Confidence intervals for a binomial proportion: Clopper–Pearson (exact) and Wilson (score).
//!
//! * Clopper & Pearson (1934), exact: the lower bound `p_L` solves `P(X ≥ k; p_L) = α/2`
//!   (0 when `k = 0`), the upper `p_U` solves `P(X ≤ k; p_U) = α/2` (1 when `k = n`), i.e. the
//!   Beta quantiles `B(α/2; k, n−k+1)` and `B(1−α/2; k+1, n−k)`. Solved by bisection on the
//!   binomial tails of [`super::binomial`] (`O(√(npq))` each), to ~1e-15 relative.
//! * Wilson (1927), score interval: with `p̂ = k/n` and `z = Φ⁻¹(1 − α/2)`,
//!   `(p̂ + z²/2n ± z·√(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n)`.

use super::binomial::{binomial_cdf, binomial_sf, check_counts};
use super::error::{StatsError, open_unit};
use super::special::normal_upper_quantile;

/// A confidence interval for a probability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Nominal coverage, e.g. 0.95.
    pub confidence: f64,
}

impl Interval {
    /// `true` when `lower ≤ x ≤ upper`.
    pub fn contains(&self, x: f64) -> bool {
        self.lower <= x && x <= self.upper
    }
}

/// Bisection for the `p` where the monotone `f(p)` crosses `target` (`increasing` says which
/// way `f` runs), to ~1e-15 relative or float adjacency.
fn solve_p(target: f64, increasing: bool, f: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..400 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi || hi - lo <= 1e-15 * hi {
            break;
        }
        if (f(mid) < target) == increasing {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Clopper–Pearson exact interval for a binomial proportion at the given `confidence`
/// (e.g. 0.95). Errors if `trials = 0`, `successes > trials` or `confidence ∉ (0, 1)`.
pub fn clopper_pearson(
    successes: u64,
    trials: u64,
    confidence: f64,
) -> Result<Interval, StatsError> {
    check_counts(successes, trials)?;
    let half_alpha = 0.5 * (1.0 - open_unit("confidence", confidence)?);
    let (k, n) = (successes, trials);
    let lower = if k == 0 {
        0.0
    } else {
        solve_p(half_alpha, true, |p| binomial_sf(k, n, p))
    };
    let upper = if k == n {
        1.0
    } else {
        solve_p(half_alpha, false, |p| binomial_cdf(k, n, p))
    };
    Ok(Interval {
        lower,
        upper,
        confidence,
    })
}

/// Wilson score interval for a binomial proportion at the given `confidence`.
/// Errors as [`clopper_pearson`].
pub fn wilson(successes: u64, trials: u64, confidence: f64) -> Result<Interval, StatsError> {
    check_counts(successes, trials)?;
    let z = normal_upper_quantile(0.5 * (1.0 - open_unit("confidence", confidence)?));
    let n = trials as f64;
    let phat = successes as f64 / n;
    let z2n = z * z / n;
    let denom = 1.0 + z2n;
    let center = (phat + 0.5 * z2n) / denom;
    let half = z / denom * (phat * (1.0 - phat) / n + 0.25 * z2n / n).sqrt();
    Ok(Interval {
        lower: if successes == 0 {
            0.0
        } else {
            (center - half).max(0.0)
        },
        upper: if successes == trials {
            1.0
        } else {
            (center + half).min(1.0)
        },
        confidence,
    })
}

#[cfg(test)]
mod tests {
    use super::super::binomial::binomial_test;
    use super::*;

    #[test]
    fn wilson_bounds_solve_the_score_equation() {
        // Second method: the bounds are the roots p of (p̂ − p)² = z² p(1 − p)/n.
        for &(k, n) in &[(7u64, 20u64), (1, 50), (499, 500), (30, 31)] {
            let w = wilson(k, n, 0.95).unwrap();
            let z = normal_upper_quantile(0.025);
            let phat = k as f64 / n as f64;
            for b in [w.lower, w.upper] {
                let lhs = (phat - b) * (phat - b);
                let rhs = z * z * b * (1.0 - b) / n as f64;
                assert!((lhs - rhs).abs() < 1e-14, "k {k} n {n} bound {b}");
            }
            assert!(w.contains(phat));
        }
        let edge = wilson(0, 10, 0.95).unwrap();
        assert_eq!(edge.lower, 0.0);
        assert!(edge.upper > 0.2 && edge.upper < 0.35, "{edge:?}");
    }

    #[test]
    fn clopper_pearson_edges_and_bad_input() {
        // k = 0: upper = 1 − (α/2)^{1/n} exactly.
        let ci = clopper_pearson(0, 10, 0.95).unwrap();
        assert_eq!(ci.lower, 0.0);
        assert!((ci.upper - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-13);
        let ci = clopper_pearson(10, 10, 0.95).unwrap();
        assert!((ci.lower - 0.025f64.powf(0.1)).abs() < 1e-13 && ci.upper == 1.0);
        assert!(binomial_test(3, 0, 0.5).is_err());
        assert!(binomial_test(4, 3, 0.5).is_err());
        assert!(binomial_test(1, 3, 1.5).is_err());
        assert!(clopper_pearson(1, 3, 1.0).is_err());
        // Degenerate nulls: p = 0 with a success is impossible, p = 1 with all successes certain.
        assert_eq!(binomial_test(1, 5, 0.0).unwrap().p_value, 0.0);
        assert_eq!(binomial_test(5, 5, 1.0).unwrap().p_value, 1.0);
    }
}
