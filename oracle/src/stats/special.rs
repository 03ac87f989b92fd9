//! Tail probabilities and quantiles of the reference distributions, accurate in the far tails.
//!
//! Every test in [`crate::stats`] ends in one of these functions. They are written for p-values:
//! the small tail is computed directly (never as `1 − cdf`), so p-values of 1e-12 keep their
//! relative precision.
//!
//! * normal two-sided p: `P(abs(Z) ≥ abs(z)) = erfc(abs(z)/√2)`, by `statrs::function::erf::erfc`
//!   (good to ~1e-10 relative);
//! * normal quantile: `Φ⁻¹(1 − q) = √2 · erfc⁻¹(2q)`, by `statrs::function::erf::erfc_inv`;
//! * Student t two-sided p: `P(abs(T_ν) ≥ abs(t)) = I_{ν/(ν+t²)}(ν/2, 1/2)`, by [`beta_reg`] below;
//! * χ² upper tail: `P(χ²_k ≥ x) = Q(k/2, x/2)`, by `statrs::function::gamma::gamma_ur`.
//!
//! The t-distribution identity is Abramowitz & Stegun 26.7.1 / Press et al., *Numerical
//! Recipes* (3rd ed.) eq. 6.14.11. The regularised incomplete beta function `I_x(a, b)` is
//! evaluated by the continued fraction of Numerical Recipes §6.4 (modified Lentz), with the
//! symmetry `I_x(a, b) = 1 − I_{1−x}(b, a)` chosen so the fraction converges fast. statrs's own
//! `beta_reg` stops after 140 terms, which is too few for `max(a, b)` beyond ~10⁴ (the fraction
//! needs `O(√max(a, b))` terms); this one allows as many as convergence needs.

use statrs::function::erf::{erfc, erfc_inv};
use statrs::function::gamma::{gamma_ur, ln_gamma};

/// Two-sided standard-normal p-value `P(|Z| ≥ |z|) = erfc(|z|/√2)`.
///
/// `z = ±∞` gives 0; NaN gives NaN.
pub fn normal_two_sided_p(z: f64) -> f64 {
    if z.is_nan() {
        return f64::NAN;
    }
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Upper standard-normal quantile: the `z` with `P(Z ≥ z) = q`, i.e. `√2 · erfc⁻¹(2q)`.
///
/// `q` must lie in `(0, 1)`; e.g. `normal_upper_quantile(0.025) = 1.959963984540054`.
pub fn normal_upper_quantile(q: f64) -> f64 {
    std::f64::consts::SQRT_2 * erfc_inv(2.0 * q)
}

/// Two-sided Student-t p-value `P(|T_ν| ≥ |t|) = I_{ν/(ν+t²)}(ν/2, 1/2)` for `ν > 0` degrees of
/// freedom (A&S 26.7.1). `ν = ∞` falls back to the normal; `t = ±∞` gives 0.
pub fn t_two_sided_p(t: f64, nu: f64) -> f64 {
    if t.is_nan() || nu.is_nan() || nu <= 0.0 {
        return f64::NAN;
    }
    if nu.is_infinite() {
        return normal_two_sided_p(t);
    }
    if t.is_infinite() {
        return 0.0;
    }
    let t2 = t * t;
    // x = ν/(ν+t²) and 1 − x = t²/(ν+t²), both formed without cancellation.
    let x = nu / (nu + t2);
    let y = t2 / (nu + t2);
    beta_reg_xy(0.5 * nu, 0.5, x, y)
}

/// Upper Student-t quantile: the `t ≥ 0` with `P(T_ν ≥ t) = q` for `q ∈ (0, 1/2]`, found by
/// bisection on [`t_two_sided_p`] (which is monotone in `t`) to full f64 resolution.
///
/// # Panics
/// If `q ∉ (0, 1/2]` or `nu ≤ 0` (callers in this crate validate first).
pub fn t_upper_quantile(q: f64, nu: f64) -> f64 {
    assert!(
        q > 0.0 && q <= 0.5,
        "t_upper_quantile needs q in (0, 1/2], got {q}"
    );
    assert!(nu > 0.0, "t_upper_quantile needs nu > 0, got {nu}");
    if nu.is_infinite() {
        return normal_upper_quantile(q);
    }
    let target = 2.0 * q;
    let mut lo = 0.0_f64;
    let mut hi = 1.0_f64;
    while t_two_sided_p(hi, nu) > target {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if t_two_sided_p(mid, nu) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Upper tail of the χ² distribution with `k > 0` degrees of freedom, `P(χ²_k ≥ x) = Q(k/2, x/2)`
/// (regularised upper incomplete gamma; Numerical Recipes eq. 6.14.36). `x ≤ 0` gives 1,
/// `x = ∞` gives 0.
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    if x.is_nan() || k.is_nan() || k <= 0.0 {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    gamma_ur(0.5 * k, 0.5 * x)
}

/// Regularised incomplete beta function `I_x(a, b) = B(x; a, b)/B(a, b)` for `a, b > 0`,
/// `x ∈ [0, 1]` (Numerical Recipes §6.4).
pub fn beta_reg(a: f64, b: f64, x: f64) -> f64 {
    beta_reg_xy(a, b, x, 1.0 - x)
}

/// `I_x(a, b)` given both `x` and `y = 1 − x`, so a caller who knows `1 − x` exactly (e.g. a tail
/// probability `p` near 0 or 1) loses nothing to rounding.
pub(crate) fn beta_reg_xy(a: f64, b: f64, x: f64, y: f64) -> f64 {
    debug_assert!(
        a > 0.0 && b > 0.0,
        "beta_reg needs a, b > 0 (a = {a}, b = {b})"
    );
    if x.is_nan() || y.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    if y <= 0.0 {
        return 1.0;
    }
    // Prefactor x^a y^b / B(a, b), in logs.
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * y.ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, y) / b
    }
}

/// The continued fraction for `I_x(a, b)` (Numerical Recipes `betacf`, modified Lentz method),
/// allowed `O(√max(a, b))` terms as its convergence requires.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const EPS: f64 = 1e-16;
    const FPMIN: f64 = f64::MIN_POSITIVE / 1e-16;
    let max_iter = 300 + (20.0 * a.max(b).sqrt()) as usize;
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let clamp = |v: f64| if v.abs() < FPMIN { FPMIN } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / clamp(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=max_iter {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / clamp(1.0 + aa * d);
        c = clamp(1.0 + aa / c);
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / clamp(1.0 + aa * d);
        c = clamp(1.0 + aa / c);
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn normal_tail_matches_tabulated_values() {
        // Abramowitz & Stegun table 26.1 / R: 2*pnorm(-1.959963984540054) = 0.05,
        // 2*pnorm(-3) = 0.002699796063260, 2*pnorm(-10) = 1.523970604832105e-23.
        // statrs's erfc is good to ~1e-10 relative (erfc(1) = 0.157299207057285 against the
        // true 0.15729920705028513), hence the tolerance.
        assert!(rel(normal_two_sided_p(1.959963984540054), 0.05) < 1e-9);
        assert!(rel(normal_two_sided_p(-3.0), 0.002699796063260) < 1e-9);
        assert!(rel(normal_two_sided_p(10.0), 1.523970604832105e-23) < 1e-9);
        assert_eq!(normal_two_sided_p(0.0), 1.0);
        assert_eq!(normal_two_sided_p(f64::INFINITY), 0.0);
        assert!((normal_upper_quantile(0.025) - 1.959963984540054).abs() < 1e-12);
        assert!((normal_upper_quantile(0.005) - 2.575829303548901).abs() < 1e-12);
    }

    #[test]
    fn t_quantiles_match_the_standard_table() {
        // Two-sided 95 % / 99 % critical values (any t table, e.g. NIST/SEMATECH e-Handbook
        // §1.3.6.7.2): t(0.975; 1) = 12.7062, t(0.975; 5) = 2.5706, t(0.975; 10) = 2.2281,
        // t(0.995; 3) = 5.8409, t(0.975; 30) = 2.0423.
        let table = [
            (0.025, 1.0, 12.706205),
            (0.025, 5.0, 2.570582),
            (0.025, 10.0, 2.228139),
            (0.005, 3.0, 5.840909),
            (0.025, 30.0, 2.042272),
        ];
        for (q, nu, t) in table {
            let got = t_upper_quantile(q, nu);
            assert!((got - t).abs() < 2e-6, "t({q}; {nu}) = {got}, table {t}");
            assert!(rel(t_two_sided_p(got, nu), 2.0 * q) < 1e-10);
        }
    }

    #[test]
    fn t_with_one_dof_is_cauchy() {
        // For ν = 1, P(|T| ≥ t) = 1 − (2/π) atan t exactly.
        for t in [0.1, 1.0, 3.0, 50.0, 1e4] {
            let exact = 1.0 - 2.0 / std::f64::consts::PI * f64::atan(t);
            assert!(rel(t_two_sided_p(t, 1.0), exact) < 1e-10, "t = {t}");
        }
    }

    /// Abramowitz & Stegun 26.7.3–26.7.4: the closed form of `A(t|ν) = P(|T_ν| < t)` for
    /// integer ν, with `θ = atan(t/√ν)`:
    /// odd ν:  `(2/π)(θ + sinθ·(cosθ + (2/3)cos³θ + … + (2·4⋯(ν−3))/(1·3⋯(ν−2)) cos^{ν−2}θ))`,
    /// even ν: `sinθ·(1 + (1/2)cos²θ + … + (1·3⋯(ν−3))/(2·4⋯(ν−2)) cos^{ν−2}θ)`.
    fn a_and_s_two_sided_p(t: f64, nu: u32) -> f64 {
        let theta = (t / f64::from(nu).sqrt()).atan();
        let (s, c) = theta.sin_cos();
        let a = if nu % 2 == 1 {
            let (mut term, mut sum) = (c, 0.0);
            let mut j = 1;
            while j + 2 <= nu {
                sum += term;
                term *= c * c * f64::from(j + 1) / f64::from(j + 2);
                j += 2;
            }
            let series = if nu == 1 { 0.0 } else { s * sum };
            2.0 / std::f64::consts::PI * (theta + series)
        } else {
            let (mut term, mut sum) = (1.0, 0.0);
            let mut j = 0;
            while j + 2 <= nu {
                sum += term;
                term *= c * c * f64::from(j + 1) / f64::from(j + 2);
                j += 2;
            }
            s * sum
        };
        1.0 - a
    }

    #[test]
    fn t_tail_matches_abramowitz_stegun_closed_forms() {
        for nu in 1..=9u32 {
            for t in [0.2, 1.0, 2.5, 7.0] {
                let exact = a_and_s_two_sided_p(t, nu);
                let got = t_two_sided_p(t, f64::from(nu));
                assert!(rel(got, exact) < 1e-9, "nu {nu} t {t}: {got} vs {exact}");
            }
        }
        // ν = 2 is also 1 − t/√(2 + t²).
        let t = 1.5f64;
        assert!(rel(t_two_sided_p(t, 2.0), 1.0 - t / (2.0 + t * t).sqrt()) < 1e-12);
    }

    #[test]
    fn t_with_huge_dof_approaches_the_normal() {
        // |P_t − P_normal| = O(1/ν); at ν = 1e6 and 1e7 that is far below 1e-4 relative for
        // |t| ≤ 4, while an unconverged continued fraction would be off by far more.
        for nu in [1e6, 1e7] {
            for t in [0.5, 2.0, 4.0] {
                let (pt, pn) = (t_two_sided_p(t, nu), normal_two_sided_p(t));
                assert!(pt >= pn, "t tails are heavier than normal ones");
                assert!(rel(pt, pn) < 1e-4, "nu {nu} t {t}: {pt} vs {pn}");
            }
        }
    }

    #[test]
    fn chi2_tail_matches_closed_forms() {
        // k = 2: P(χ² ≥ x) = exp(−x/2). k = 1: P(χ² ≥ x) = erfc(√(x/2)).
        for x in [0.1, 2.0, 10.0, 100.0] {
            assert!(rel(chi2_sf(x, 2.0), (-0.5 * x).exp()) < 1e-12);
            assert!(rel(chi2_sf(x, 1.0), erfc((0.5 * x).sqrt())) < 1e-9);
        }
        // Table value: χ²(0.95; 10) = 18.307038 (NIST e-Handbook §1.3.6.7.4).
        assert!((chi2_sf(18.307038, 10.0) - 0.05).abs() < 1e-7);
        assert_eq!(chi2_sf(0.0, 3.0), 1.0);
        // Many cells (a 256×256 image): against the Wilson–Hilferty cube-root normal
        // approximation, whose error is O(1/k), i.e. ~1e-5 here.
        let k = 65536.0f64;
        for z in [0.0, 2.0, 4.0] {
            let x = k + z * (2.0 * k).sqrt();
            let v = 2.0 / (9.0 * k);
            let zw = ((x / k).cbrt() - (1.0 - v)) / v.sqrt();
            let wh = 0.5 * erfc(zw / std::f64::consts::SQRT_2);
            assert!(
                rel(chi2_sf(x, k), wh) < 1e-3,
                "z {z}: {} vs {wh}",
                chi2_sf(x, k)
            );
        }
        assert_eq!(chi2_sf(f64::INFINITY, 3.0), 0.0);
    }

    #[test]
    fn beta_reg_agrees_with_statrs_where_statrs_converges_and_with_symmetry() {
        for &(a, b, x) in &[
            (2.0, 3.0, 0.4),
            (0.5, 7.5, 0.1),
            (30.0, 40.0, 0.45),
            (5.0, 0.5, 0.9),
        ] {
            let ours = beta_reg(a, b, x);
            let theirs = statrs::function::beta::beta_reg(a, b, x);
            assert!(
                (ours - theirs).abs() < 1e-13,
                "I_{x}({a},{b}): {ours} vs {theirs}"
            );
            assert!((ours + beta_reg(b, a, 1.0 - x) - 1.0).abs() < 1e-13);
        }
        // I_x(1, b) = 1 − (1 − x)^b exactly.
        assert!(rel(beta_reg(1.0, 4.0, 0.3), 1.0 - 0.7f64.powi(4)) < 1e-13);
    }
}
