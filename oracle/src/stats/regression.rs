//! Log–log regression of error against sample count, for convergence-rate checks.
//!
//! Monte Carlo RMSE behaves as `err ≈ C·n^s`: `s = −1/2` for independent random samples, and
//! for pixels crossed by an edge `s = −3/4` with jittered (stratified) samples (Mitchell 1996,
//! "Consequences of stratified sampling in graphics", SIGGRAPH '96). Taking logs,
//! `ln err = ln C + s·ln n`, a straight line fitted by ordinary least squares
//! (e.g. Press et al., *Numerical Recipes* 3rd ed. §15.2; Montgomery & Runger §11):
//!
//! ```text
//! x̄, ȳ means;  Sxx = Σ(x−x̄)²;  Sxy = Σ(x−x̄)(y−ȳ)
//! slope b = Sxy/Sxx;  intercept a = ȳ − b·x̄
//! s² = Σ (y − a − b x)² / (n − 2);  se(b) = √(s²/Sxx)
//! CI: b ± t_{1−α/2, n−2} · se(b)
//! ```
//!
//! The CI assumes independent, homoscedastic errors in `ln err` — true enough when each point
//! comes from an independent render (use different seeds per sample count) and its RMSE is
//! averaged over many pixels, since the relative noise of an RMSE is then about the same at
//! every `n`. The fit is only as good as the asymptotic regime: exclude sample counts so small
//! that the rate has not set in.

use super::error::{StatsError, finite, open_unit};
use super::special::{t_two_sided_p, t_upper_quantile};
use super::ttest::TTest;

/// An ordinary least-squares line `y = intercept + slope·x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearFit {
    /// Fitted slope `b`.
    pub slope: f64,
    /// Fitted intercept `a`.
    pub intercept: f64,
    /// Standard error of the slope, `√(s²/Sxx)`.
    pub slope_std_error: f64,
    /// Residual standard deviation `s`.
    pub residual_std_error: f64,
    /// Coefficient of determination `R² = 1 − SSE/Syy` (1 for a perfect fit).
    pub r_squared: f64,
    /// Number of points.
    pub points: usize,
}

/// The verdict of [`LinearFit::slope_check`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeCheck {
    /// Lower end of the slope's confidence interval.
    pub lower: f64,
    /// Upper end.
    pub upper: f64,
    /// The interval contains the theoretical slope.
    pub contains_theory: bool,
    /// The interval excludes the competing slope.
    pub excludes_other: bool,
}

impl SlopeCheck {
    /// Both conditions hold: the data support the theory and can tell it from the alternative.
    pub fn pass(&self) -> bool {
        self.contains_theory && self.excludes_other
    }
}

impl LinearFit {
    /// Residual degrees of freedom `n − 2`.
    pub fn dof(&self) -> f64 {
        self.points as f64 - 2.0
    }

    /// Two-sided confidence interval `b ± t_{1−α/2, n−2}·se(b)` at `confidence` (e.g. 0.95).
    /// A perfect fit (`se = 0`) gives the single point `[b, b]`.
    pub fn slope_ci(&self, confidence: f64) -> Result<(f64, f64), StatsError> {
        let alpha = 1.0 - open_unit("confidence", confidence)?;
        let half = t_upper_quantile(0.5 * alpha, self.dof()) * self.slope_std_error;
        Ok((self.slope - half, self.slope + half))
    }

    /// Does the slope's CI at `confidence` contain `s_theory` and exclude `s_other`?
    /// (E.g. jittered edge pixels: theory −0.75, other −0.5.)
    pub fn slope_check(
        &self,
        confidence: f64,
        s_theory: f64,
        s_other: f64,
    ) -> Result<SlopeCheck, StatsError> {
        let (lower, upper) = self.slope_ci(confidence)?;
        Ok(SlopeCheck {
            lower,
            upper,
            contains_theory: lower <= s_theory && s_theory <= upper,
            excludes_other: !(lower <= s_other && s_other <= upper),
        })
    }

    /// t-test of H₀ `slope = s0`: `t = (b − s0)/se(b)` on `n − 2` dof, two-sided.
    pub fn slope_test(&self, s0: f64) -> TTest {
        let difference = self.slope - s0;
        let se = self.slope_std_error;
        let statistic = if se > 0.0 {
            difference / se
        } else if difference == 0.0 {
            0.0
        } else {
            f64::INFINITY.copysign(difference)
        };
        TTest {
            statistic,
            dof: self.dof(),
            p_value: t_two_sided_p(statistic, self.dof()),
            difference,
            std_error: se,
        }
    }

    /// The fitted line at `x`.
    pub fn predict(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// Ordinary least squares of `y` on `x`. Errors with fewer than 3 points (no residual degree of
/// freedom), mismatched lengths, non-finite values, or all `x` equal.
pub fn linear_fit(x: &[f64], y: &[f64]) -> Result<LinearFit, StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch {
            left: x.len(),
            right: y.len(),
        });
    }
    if x.len() < 3 {
        return Err(StatsError::TooFew {
            what: "points",
            needed: 3,
            got: x.len(),
        });
    }
    for i in 0..x.len() {
        finite(&format!("x[{i}]"), x[i])?;
        finite(&format!("y[{i}]"), y[i])?;
    }
    let n = x.len() as f64;
    let xm = x.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (xi, yi) in x.iter().zip(y) {
        let (dx, dy) = (xi - xm, yi - ym);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    if sxx == 0.0 {
        return Err(StatsError::invalid(
            "x",
            x[0],
            "needs at least two distinct values",
        ));
    }
    let slope = sxy / sxx;
    let intercept = ym - slope * xm;
    let sse: f64 = x
        .iter()
        .zip(y)
        .map(|(xi, yi)| (yi - intercept - slope * xi).powi(2))
        .sum();
    let s2 = sse / (n - 2.0);
    Ok(LinearFit {
        slope,
        intercept,
        slope_std_error: (s2 / sxx).sqrt(),
        residual_std_error: s2.sqrt(),
        r_squared: if syy > 0.0 { 1.0 - sse / syy } else { 1.0 },
        points: x.len(),
    })
}

/// Least-squares fit of `ln err` on `ln n`: the slope is the convergence rate `s` of
/// `err ≈ C·n^s`. Errors unless every sample count and error is positive and finite.
pub fn loglog_fit(sample_counts: &[f64], errors: &[f64]) -> Result<LinearFit, StatsError> {
    let logs = |what: &'static str, v: &[f64]| -> Result<Vec<f64>, StatsError> {
        v.iter()
            .enumerate()
            .map(|(i, &x)| {
                if x > 0.0 && x.is_finite() {
                    Ok(x.ln())
                } else {
                    Err(StatsError::invalid(
                        format!("{what}[{i}]"),
                        x,
                        "must be positive and finite",
                    ))
                }
            })
            .collect()
    };
    linear_fit(
        &logs("sample_counts", sample_counts)?,
        &logs("errors", errors)?,
    )
}

#[cfg(test)]
mod tests {
    use super::super::binomial::binomial_test;
    use super::*;

    /// splitmix64 → Box–Muller standard normals, fixed seed.
    fn normals(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        let mut uniform = move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        move || {
            let (u1, u2) = (1.0 - uniform(), uniform());
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        }
    }

    #[test]
    fn hand_computed_fit() {
        // x = 1..5, y = (2.2, 4.1, 6.3, 7.9, 10.1): Sxx = 10, Sxy = 19.6 → b = 1.96,
        // a = 6.12 − 5.88 = 0.24; residuals (0, −.06, .18, −.18, .06), SSE = 0.072, s² = 0.024,
        // se(b) = √0.0024; 95 % half-width t(0.975; 3)·se = 3.182446·0.0489898 = 0.155907.
        let f = linear_fit(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.2, 4.1, 6.3, 7.9, 10.1]).unwrap();
        assert!((f.slope - 1.96).abs() < 1e-13 && (f.intercept - 0.24).abs() < 1e-13);
        assert!((f.slope_std_error - 0.0024f64.sqrt()).abs() < 1e-13);
        let (lo, hi) = f.slope_ci(0.95).unwrap();
        assert!((hi - lo - 2.0 * 0.155907).abs() < 2e-6, "{lo} {hi}");
        assert!((f.predict(3.0) - 6.12).abs() < 1e-13);
    }

    #[test]
    fn recovers_a_known_slope_of_minus_one_half_and_tells_it_from_minus_three_quarters() {
        // err = 2·n^{−1/2}·exp(0.05·ε), n = 4 … 4096 (11 doublings), ε ~ N(0, 1).
        let mut eps = normals(3);
        let ns: Vec<f64> = (2..=12).map(|k| f64::from(1u32 << k)).collect();
        let errs: Vec<f64> = ns
            .iter()
            .map(|n| 2.0 * n.powf(-0.5) * (0.05 * eps()).exp())
            .collect();
        let f = loglog_fit(&ns, &errs).unwrap();
        assert!((f.slope + 0.5).abs() < 0.03, "{f:?}");
        let check = f.slope_check(0.99, -0.5, -0.75).unwrap();
        assert!(check.pass(), "{check:?}");
        assert!(f.slope_test(-0.5).p_value > 0.01);
        assert!(f.slope_test(-0.75).p_value < 1e-6);
        // The other way round it must fail: −0.75 as "theory" is not in the interval.
        assert!(!f.slope_check(0.99, -0.75, -0.5).unwrap().pass());
    }

    /// Replicates for the coverage check and the KS/binomial level it is judged at (fixed seed;
    /// with a random seed a correct CI would fail this with probability 1e-3).
    const COVERAGE_REPS: u64 = 400;
    const COVERAGE_ALPHA: f64 = 1e-3;

    #[test]
    fn ninety_five_percent_interval_covers_the_true_slope_95_percent_of_the_time() {
        let mut eps = normals(17);
        let ns: Vec<f64> = (1..=6).map(|k| f64::from(1u32 << (2 * k))).collect();
        let mut covered = 0;
        for _ in 0..COVERAGE_REPS {
            let errs: Vec<f64> = ns
                .iter()
                .map(|n| n.powf(-0.75) * (0.3 * eps()).exp())
                .collect();
            let (lo, hi) = loglog_fit(&ns, &errs).unwrap().slope_ci(0.95).unwrap();
            covered += u64::from(lo <= -0.75 && -0.75 <= hi);
        }
        let t = binomial_test(covered, COVERAGE_REPS, 0.95).unwrap();
        assert!(
            t.p_value > COVERAGE_ALPHA,
            "covered {covered}/{COVERAGE_REPS}: {t:?}"
        );
    }

    #[test]
    fn perfect_fit_and_bad_input() {
        let ns = [1.0, 10.0, 100.0, 1000.0];
        let errs: Vec<f64> = ns.iter().map(|n: &f64| 3.0 * n.powf(-0.5)).collect();
        let f = loglog_fit(&ns, &errs).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-14 && f.slope_std_error < 1e-14);
        assert!((f.r_squared - 1.0).abs() < 1e-12);
        assert!(loglog_fit(&[1.0, 2.0], &[1.0, 0.5]).is_err());
        assert!(loglog_fit(&[1.0, 2.0, 4.0], &[1.0, 0.0, 0.5]).is_err());
        assert!(linear_fit(&[2.0, 2.0, 2.0], &[1.0, 2.0, 3.0]).is_err());
        assert!(linear_fit(&[1.0, 2.0, 3.0], &[1.0, 2.0]).is_err());
    }
}
