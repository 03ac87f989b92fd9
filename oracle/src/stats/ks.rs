//! One-sample Kolmogorov–Smirnov test against Uniform(0, 1), for p-value calibration: over K
//! seeds, a correct test's p-values are uniform.
//!
//! Statistic (Kolmogorov 1933), with `x_(1) ≤ … ≤ x_(n)` the sorted sample:
//!
//! ```text
//! D = max(D⁺, D⁻),   D⁺ = max_i (i/n − x_(i)),   D⁻ = max_i (x_(i) − (i − 1)/n)
//! ```
//!
//! p-value `P(D_n ≥ d)`, computed by:
//!
//! * **n ≤ [`KS_EXACT_MAX_N`]**: the exact distribution by Marsaglia, Tsang & Wang (2003),
//!   "Evaluating Kolmogorov's distribution", *J. Stat. Software* 8(18): `P(D_n < d) =
//!   (n!/nⁿ)·(Hⁿ)_{kk}` with `k = ⌊nd⌋ + 1` and `H` a `(2k−1)²` matrix built from
//!   `h = k − nd`, the power taken by repeated squaring with a separately tracked decimal
//!   exponent. Accuracy ~13 digits. As in the authors' code, the far right tail (`s = nd² >
//!   7.24`, or `s > 3.76` with `n > 99`, i.e. p below ≈ 10⁻³) uses their approximation
//!   `P(D_n ≥ d) ≈ 2·exp(−(2.000071 + 0.331/√n + 1.409/n)·s)`, good to ~7 digits absolute —
//!   ample where every sensible α rejects ([`KsMethod::ExactTailApprox`]).
//! * **n > [`KS_EXACT_MAX_N`]**: Kolmogorov's limiting distribution
//!   `P(√n D ≥ λ) → Q(λ) = 2 Σ_{j≥1} (−1)^{j−1} e^{−2j²λ²}` (Kolmogorov 1933; Press et al.,
//!   *Numerical Recipes* 3rd ed. §14.3.3, which also gives the faster series
//!   `1 − Q(λ) = (√(2π)/λ) Σ_{j≥1} e^{−(2j−1)²π²/(8λ²)}` used for `λ < 1.18`), evaluated at
//!   Vrbik's (2018) small-sample-corrected argument `λ = √n·d + 1/(6√n) + (√n·d − 1)/(4n)`
//!   (J. Vrbik, "Small-sample corrections to Kolmogorov–Smirnov test statistic", *Pioneer J.
//!   Theor. Appl. Statistics* 15, 2018). Against the exact values at n = 1000 its relative
//!   error is below 1e-4 for p > 0.05 and below 3e-3 down to p = 10⁻³ (test
//!   `asymptotic_agrees_with_exact_near_the_switch`), shrinking as n grows. Stephens' (1970)
//!   better-known `λ = (√n + 0.12 + 0.11/√n)·d` is 5–10× less accurate there.

use super::error::StatsError;

/// Largest sample size for which the exact Marsaglia–Tsang–Wang p-value is used (cost grows as
/// `(n·d)³ log n`; at n = 1000 one evaluation is a few milliseconds).
pub const KS_EXACT_MAX_N: usize = 1000;

/// How a KS p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KsMethod {
    /// Marsaglia–Tsang–Wang exact matrix method.
    Exact,
    /// Marsaglia–Tsang–Wang's own far-right-tail approximation (p ≲ 10⁻³).
    ExactTailApprox,
    /// Kolmogorov's limiting distribution with Stephens' correction.
    Asymptotic,
}

/// The result of [`ks_uniform`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsTest {
    /// `D = sup |F_n(x) − x|`.
    pub statistic: f64,
    /// Sample size.
    pub n: usize,
    /// `P(D_n ≥ D)` under H₀ (the sample is i.i.d. Uniform(0, 1)).
    pub p_value: f64,
    /// Which formula gave `p_value`.
    pub method: KsMethod,
}

impl KsTest {
    /// `true` when uniformity is rejected at level `alpha` (`p_value < alpha`).
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }
}

/// Two-sided one-sample KS test of `samples` against Uniform(0, 1).
///
/// Errors on an empty sample or a value outside `[0, 1]` (including NaN).
pub fn ks_uniform(samples: &[f64]) -> Result<KsTest, StatsError> {
    if samples.is_empty() {
        return Err(StatsError::TooFew {
            what: "samples",
            needed: 1,
            got: 0,
        });
    }
    for (i, &x) in samples.iter().enumerate() {
        if !(0.0..=1.0).contains(&x) {
            return Err(StatsError::invalid(
                format!("samples[{i}]"),
                x,
                "must lie in [0, 1]",
            ));
        }
    }
    let mut xs = samples.to_vec();
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    let nf = n as f64;
    let d = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| ((i + 1) as f64 / nf - x).max(x - i as f64 / nf))
        .fold(0.0, f64::max);
    let (p_value, method) = ks_p_value(n, d);
    Ok(KsTest {
        statistic: d,
        n,
        p_value,
        method,
    })
}

/// `P(D_n ≥ d)` for the two-sided one-sample KS statistic, with the method chosen as in the
/// [module docs](self).
///
/// # Panics
/// If `n = 0` ([`ks_uniform`] rejects an empty sample before calling this).
pub fn ks_p_value(n: usize, d: f64) -> (f64, KsMethod) {
    assert!(n >= 1, "ks_p_value needs n >= 1");
    let nf = n as f64;
    if d <= 0.5 / nf {
        // D_n ≥ 1/(2n) always.
        return (1.0, KsMethod::Exact);
    }
    if d >= 1.0 {
        return (0.0, KsMethod::Exact);
    }
    if n > KS_EXACT_MAX_N {
        return (asymptotic_p(n, d), KsMethod::Asymptotic);
    }
    let s = d * d * nf;
    if s > 7.24 || (s > 3.76 && n > 99) {
        let p = 2.0 * (-(2.000071 + 0.331 / nf.sqrt() + 1.409 / nf) * s).exp();
        return (p.clamp(0.0, 1.0), KsMethod::ExactTailApprox);
    }
    ((1.0 - mtw_cdf(n, d)).clamp(0.0, 1.0), KsMethod::Exact)
}

/// Kolmogorov's limit law at Vrbik's corrected argument (see the module docs).
fn asymptotic_p(n: usize, d: f64) -> f64 {
    let nf = n as f64;
    let x = nf.sqrt() * d;
    kolmogorov_q(x + 1.0 / (6.0 * nf.sqrt()) + (x - 1.0) / (4.0 * nf))
}

/// Kolmogorov's limiting survival function `Q(λ) = P(K ≥ λ)`.
fn kolmogorov_q(lambda: f64) -> f64 {
    use std::f64::consts::PI;
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.18 {
        let y = -PI * PI / (8.0 * lambda * lambda);
        let w = (2.0 * PI).sqrt() / lambda;
        let sum: f64 = (1..=6)
            .map(|j| (y * ((2 * j - 1) * (2 * j - 1)) as f64).exp())
            .sum();
        (1.0 - w * sum).clamp(0.0, 1.0)
    } else {
        let mut sum = 0.0;
        for j in 1..=100 {
            let jf = j as f64;
            let term = (-2.0 * jf * jf * lambda * lambda).exp();
            sum += if j % 2 == 1 { term } else { -term };
            if term < 1e-17 * sum.abs() {
                break;
            }
        }
        (2.0 * sum).clamp(0.0, 1.0)
    }
}

/// Marsaglia–Tsang–Wang: `P(D_n < d)`.
fn mtw_cdf(n: usize, d: f64) -> f64 {
    let nf = n as f64;
    let k = (nf * d) as usize + 1;
    let m = 2 * k - 1;
    let h = k as f64 - nf * d;
    let mut hm = vec![0.0; m * m];
    for i in 0..m {
        for j in 0..m {
            if i + 1 >= j {
                hm[i * m + j] = 1.0;
            }
        }
    }
    for i in 0..m {
        hm[i * m] -= h.powi(i as i32 + 1);
        hm[(m - 1) * m + i] -= h.powi((m - i) as i32);
    }
    if 2.0 * h - 1.0 > 0.0 {
        hm[(m - 1) * m] += (2.0 * h - 1.0).powi(m as i32);
    }
    for i in 0..m {
        for j in 0..m {
            if i + 1 > j {
                for g in 1..=(i + 1 - j) {
                    hm[i * m + j] /= g as f64;
                }
            }
        }
    }
    let (q, mut e) = mat_power(&hm, 0, m, n);
    let mut s = q[(k - 1) * m + k - 1];
    for i in 1..=n {
        s = s * i as f64 / nf;
        if s < 1e-140 {
            s *= 1e140;
            e -= 140;
        }
    }
    s * 10f64.powi(e)
}

fn mat_mul(a: &[f64], b: &[f64], m: usize) -> Vec<f64> {
    let mut c = vec![0.0; m * m];
    for i in 0..m {
        for k in 0..m {
            let aik = a[i * m + k];
            if aik == 0.0 {
                continue;
            }
            for j in 0..m {
                c[i * m + j] += aik * b[k * m + j];
            }
        }
    }
    c
}

/// `Aⁿ` as (matrix, decimal exponent), rescaled by 10⁻¹⁴⁰ whenever the centre entry passes 10¹⁴⁰.
fn mat_power(a: &[f64], ea: i32, m: usize, n: usize) -> (Vec<f64>, i32) {
    if n == 1 {
        return (a.to_vec(), ea);
    }
    let (v, ev) = mat_power(a, ea, m, n / 2);
    let b = mat_mul(&v, &v, m);
    let eb = 2 * ev;
    let (mut v, mut ev) = if n.is_multiple_of(2) {
        (b, eb)
    } else {
        (mat_mul(a, &b, m), ea + eb)
    };
    if v[(m / 2) * m + m / 2] > 1e140 {
        v.iter_mut().for_each(|x| *x *= 1e-140);
        ev += 140;
    }
    (v, ev)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn n_equals_one_has_a_closed_form() {
        // D_1 = max(x, 1 − x), so P(D_1 ≥ d) = 2(1 − d) for d ∈ [1/2, 1].
        for d in [0.55, 0.7, 0.9, 0.99] {
            let (p, _) = ks_p_value(1, d);
            assert!((p - 2.0 * (1.0 - d)).abs() < 1e-12, "d = {d}: {p}");
        }
    }

    #[test]
    fn exact_p_values_reproduce_millers_critical_value_table() {
        // Miller (1956), JASA 51, table 1: two-sided critical values D(n, α).
        let table = [
            (5, 0.05, 0.56328),
            (5, 0.01, 0.66853),
            (10, 0.05, 0.40925),
            (10, 0.01, 0.48893),
            (20, 0.05, 0.29408),
            (20, 0.20, 0.23156),
        ];
        for (n, alpha, d) in table {
            let (p, method) = ks_p_value(n, d);
            assert_eq!(method, KsMethod::Exact);
            assert!(
                (p - alpha).abs() < 1e-3 * alpha.max(0.05),
                "n {n} d {d}: p {p}, α {alpha}"
            );
        }
    }

    #[test]
    fn asymptotic_agrees_with_exact_near_the_switch() {
        // Two independent methods (matrix power vs. corrected limit law), both at n = 1000.
        let n = KS_EXACT_MAX_N;
        for (d, tol) in [
            (0.02, 1e-4),
            (0.03, 1e-4),
            (0.04, 1e-4),
            (0.05, 1e-3),
            (0.06, 3e-3),
        ] {
            let (exact, m) = ks_p_value(n, d);
            assert_eq!(m, KsMethod::Exact);
            let asym = asymptotic_p(n, d);
            assert!(
                ((exact - asym) / exact).abs() < tol,
                "d {d}: {exact} vs {asym}"
            );
        }
        assert_eq!(ks_p_value(n + 1, 0.03).1, KsMethod::Asymptotic);
    }

    #[test]
    fn exact_distribution_matches_simulation() {
        // Second method: simulate D_8 with a fixed-seed splitmix64 and compare the empirical
        // tail frequency at a few thresholds with the exact p-value. Tolerance: 4.5 binomial
        // standard errors (false alarm ≈ 7e-6 per threshold with a random seed).
        const SIGMAS: f64 = 4.5;
        const REPS: usize = 20_000;
        let mut state = 0x1234_5678_9ABC_DEF0u64;
        let mut next = || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let ds: Vec<f64> = (0..REPS)
            .map(|_| {
                let xs: Vec<f64> = (0..8).map(|_| next()).collect();
                ks_uniform(&xs).unwrap().statistic
            })
            .collect();
        for d in [0.25, 0.35, 0.45] {
            let (p, _) = ks_p_value(8, d);
            let freq = ds.iter().filter(|&&x| x >= d).count() as f64 / REPS as f64;
            let se = (p * (1.0 - p) / REPS as f64).sqrt();
            assert!(
                (freq - p).abs() < SIGMAS * se,
                "d {d}: simulated {freq}, exact {p}"
            );
        }
    }

    #[test]
    fn statistic_of_a_hand_sample() {
        // Sorted 0.1, 0.4, 0.7: D⁺ = max(1/3−0.1, 2/3−0.4, 1−0.7) = 0.3, D⁻ = max(0.1, 0.4−1/3,
        // 0.7−2/3) = 0.1, so D = 0.3.
        let r = ks_uniform(&[0.7, 0.1, 0.4]).unwrap();
        assert!((r.statistic - 0.3).abs() < 1e-15);
        assert_eq!(r.n, 3);
        assert!(r.p_value > 0.5 && r.p_value < 1.0);
    }

    #[test]
    fn evenly_spaced_points_are_accepted_and_a_squeezed_sample_rejected() {
        let even: Vec<f64> = (0..500).map(|i| (i as f64 + 0.5) / 500.0).collect();
        let r = ks_uniform(&even).unwrap();
        assert!((r.statistic - 0.001).abs() < 1e-12 && r.p_value == 1.0);
        let squeezed: Vec<f64> = even.iter().map(|x| x * x).collect();
        assert!(ks_uniform(&squeezed).unwrap().p_value < 1e-10);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(ks_uniform(&[]).is_err());
        assert!(ks_uniform(&[0.5, 1.5]).is_err());
        assert!(ks_uniform(&[f64::NAN]).is_err());
    }
}
