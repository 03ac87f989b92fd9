//! Pearson's χ² goodness-of-fit test with pooling of low-expectation cells (Mitsuba 3's scheme)
//! and a diagnostics table for failures.
//!
//! # Statistic
//! `X² = Σ_i (O_i − E_i)²/E_i` over the cells left after pooling; under H₀ approximately
//! `χ²(k − 1 − f)` with `k` the number of cells and `f` the number of parameters fitted from
//! the same data (Pearson 1900; Press et al., *Numerical Recipes* 3rd ed. §14.3.1). The p-value
//! is the upper tail `Q((k−1−f)/2, X²/2)`.
//!
//! # Pooling (Mitsuba 3, `chi2.py` / `math.h::chi2`)
//! The χ² approximation needs every `E_i` to be not too small (the usual rule: ≥ 5). Cells are
//! visited in order of increasing expected count (ties by index); a cell with `E_i` below the
//! threshold is added to the current *pool*, and whenever the pool's expected count reaches the
//! threshold the pool is closed and becomes one cell. Cells at or above the threshold stay
//! cells of their own. One detail differs from Mitsuba, which keeps an unfinished final pool as
//! a cell even though its expectation is below the threshold: here that remainder joins the last
//! closed pool, or, if there is none, the smallest unpooled cell, so no cell of the test has
//! `E < threshold` unless the whole table does.
//!
//! # Special cells
//! * `E_i = 0, O_i = 0`: ignored (no information; Mitsuba does the same).
//! * `E_i = 0, O_i > 0`: an impossible observation: `X² = ∞`, `p = 0` (Mitsuba fails the test
//!   with the same message). Such cells are listed first in the diagnostics.
//!
//! `expected` should sum to the observed total (it does for `probs × N` with `Σ probs = 1`);
//! if the model puts mass outside the histogram, give that mass its own cell instead of
//! renormalising, so a density that does not integrate to 1 is detected rather than hidden.

use std::fmt::Write as _;

use super::error::{StatsError, finite_nonneg};
use super::special::chi2_sf;

/// The threshold on expected counts below which cells are pooled (the textbook rule of 5,
/// also Mitsuba's default).
pub const DEFAULT_MIN_EXPECTED: f64 = 5.0;

/// One cell of the test after pooling.
#[derive(Debug, Clone, PartialEq)]
pub struct Chi2Cell {
    /// Indices (into the input) of the cells merged here; one index for an unpooled cell.
    pub members: Vec<usize>,
    /// Observed count `O`.
    pub observed: f64,
    /// Expected count `E`.
    pub expected: f64,
}

impl Chi2Cell {
    /// `(O − E)²/E` (∞ for `E = 0 < O`).
    pub fn contribution(&self) -> f64 {
        let d = self.observed - self.expected;
        if self.expected > 0.0 {
            d * d / self.expected
        } else if d == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    /// Pearson residual `(O − E)/√E`, signed: positive means more samples than expected.
    pub fn residual(&self) -> f64 {
        let d = self.observed - self.expected;
        if self.expected > 0.0 {
            d / self.expected.sqrt()
        } else {
            f64::INFINITY.copysign(d)
        }
    }

    fn label(&self) -> String {
        match self.members.as_slice() {
            [i] => format!("{i}"),
            m if m.len() <= 4 => format!("pool{m:?}"),
            m => format!("pool[{} cells: {}, {}, …]", m.len(), m[0], m[1]),
        }
    }
}

/// The result of a χ² goodness-of-fit test.
#[derive(Debug, Clone, PartialEq)]
pub struct Chi2Test {
    /// `X² = Σ (O − E)²/E` after pooling.
    pub statistic: f64,
    /// Degrees of freedom `k − 1 − fitted`.
    pub dof: usize,
    /// Upper-tail p-value (0 if any cell is impossible).
    pub p_value: f64,
    /// Input cells that were merged into pools.
    pub pooled_in: usize,
    /// Pooled cells formed from them.
    pub pooled_out: usize,
    /// Input cells ignored because `E = O = 0`.
    pub empty_cells: usize,
    /// Input cells with `E = 0 < O` (each forces `p = 0`).
    pub impossible_cells: usize,
    /// `Σ O`.
    pub observed_total: f64,
    /// `Σ E`.
    pub expected_total: f64,
    /// The cells of the test (impossible ones first, then in order of increasing `E`).
    pub cells: Vec<Chi2Cell>,
}

impl Chi2Test {
    /// `true` when the fit is rejected at level `alpha` (`p_value < alpha`).
    pub fn rejects(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }

    /// A plain-text report: the verdict line, the totals, and the `worst` cells by
    /// contribution to `X²` (label, O, E, residual, contribution), for a failing test to print.
    pub fn diagnostics(&self, worst: usize) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "chi2 = {:.4} on {} dof, p = {:.3e} ({} cells; {} pooled into {}; {} empty; {} impossible)",
            self.statistic,
            self.dof,
            self.p_value,
            self.cells.len(),
            self.pooled_in,
            self.pooled_out,
            self.empty_cells,
            self.impossible_cells
        );
        let _ = writeln!(
            s,
            "observed total {:.6}, expected total {:.6}",
            self.observed_total, self.expected_total
        );
        let mut order: Vec<&Chi2Cell> = self.cells.iter().collect();
        order.sort_by(|a, b| b.contribution().total_cmp(&a.contribution()));
        let _ = writeln!(
            s,
            "{:<28} {:>14} {:>14} {:>10} {:>12}",
            "cell", "observed", "expected", "(O-E)/sqrtE", "(O-E)^2/E"
        );
        for c in order.into_iter().take(worst) {
            let _ = writeln!(
                s,
                "{:<28} {:>14.4} {:>14.4} {:>10.3} {:>12.4}",
                c.label(),
                c.observed,
                c.expected,
                c.residual(),
                c.contribution()
            );
        }
        s
    }
}

/// χ² goodness of fit of `observed` counts against `expected` counts, pooling below
/// [`DEFAULT_MIN_EXPECTED`]; `fitted` is the number of model parameters estimated from the data.
pub fn chi2_gof(observed: &[f64], expected: &[f64], fitted: usize) -> Result<Chi2Test, StatsError> {
    chi2_gof_pooled(observed, expected, fitted, DEFAULT_MIN_EXPECTED)
}

/// χ² goodness of fit of `observed` counts against cell probabilities: `E_i = probs_i · Σ O`.
pub fn chi2_gof_probs(
    observed: &[f64],
    probs: &[f64],
    fitted: usize,
) -> Result<Chi2Test, StatsError> {
    let total: f64 = observed.iter().sum();
    let expected: Vec<f64> = probs.iter().map(|p| p * total).collect();
    chi2_gof(observed, &expected, fitted)
}

/// χ² goodness of fit with an explicit pooling threshold `min_expected` (see the module docs).
///
/// Errors on mismatched lengths, negative or non-finite counts, or fewer than one degree of
/// freedom left after pooling (unless an impossible cell already decides the test).
pub fn chi2_gof_pooled(
    observed: &[f64],
    expected: &[f64],
    fitted: usize,
    min_expected: f64,
) -> Result<Chi2Test, StatsError> {
    if observed.len() != expected.len() {
        return Err(StatsError::LengthMismatch {
            left: observed.len(),
            right: expected.len(),
        });
    }
    finite_nonneg("min_expected", min_expected)?;
    for i in 0..observed.len() {
        finite_nonneg(&format!("observed[{i}]"), observed[i])?;
        finite_nonneg(&format!("expected[{i}]"), expected[i])?;
    }
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]).then(a.cmp(&b)));

    let mut impossible: Vec<Chi2Cell> = Vec::new();
    let mut pools: Vec<Chi2Cell> = Vec::new();
    let mut singles: Vec<Chi2Cell> = Vec::new();
    let mut open = Chi2Cell {
        members: Vec::new(),
        observed: 0.0,
        expected: 0.0,
    };
    let mut empty = 0;
    for &i in &order {
        let (o, e) = (observed[i], expected[i]);
        let cell = Chi2Cell {
            members: vec![i],
            observed: o,
            expected: e,
        };
        if e == 0.0 {
            if o == 0.0 {
                empty += 1;
            } else {
                impossible.push(cell);
            }
        } else if e < min_expected {
            open.members.push(i);
            open.observed += o;
            open.expected += e;
            if open.expected >= min_expected {
                pools.push(std::mem::replace(
                    &mut open,
                    Chi2Cell {
                        members: Vec::new(),
                        observed: 0.0,
                        expected: 0.0,
                    },
                ));
            }
        } else {
            singles.push(cell);
        }
    }
    let mut pooled_in = pools.iter().map(|p| p.members.len()).sum::<usize>();
    let mut merged_into_single = false;
    if !open.members.is_empty() {
        pooled_in += open.members.len();
        // Unfinished remainder: join the last closed pool, else the smallest single cell.
        let target = match pools.last_mut() {
            Some(last) => Some(last),
            None => {
                merged_into_single = !singles.is_empty();
                singles.first_mut()
            }
        };
        match target {
            Some(t) => {
                t.members.extend_from_slice(&open.members);
                t.observed += open.observed;
                t.expected += open.expected;
            }
            None => pools.push(open),
        }
    }
    let pooled_out = pools.len() + usize::from(merged_into_single);
    let mut cells = impossible;
    let impossible_cells = cells.len();
    cells.extend(pools);
    cells.extend(singles);

    let k = cells.len() - impossible_cells;
    let observed_total = observed.iter().sum();
    let expected_total = expected.iter().sum();
    let (statistic, dof, p_value) = if impossible_cells > 0 {
        (f64::INFINITY, (k.saturating_sub(1 + fitted)), 0.0)
    } else {
        if k < 2 + fitted {
            return Err(StatsError::TooFew {
                what: "cells after pooling (for >= 1 degree of freedom)",
                needed: 2 + fitted,
                got: k,
            });
        }
        let x2: f64 = cells.iter().map(Chi2Cell::contribution).sum();
        let dof = k - 1 - fitted;
        (x2, dof, chi2_sf(x2, dof as f64))
    };
    Ok(Chi2Test {
        statistic,
        dof,
        p_value,
        pooled_in,
        pooled_out,
        empty_cells: empty,
        impossible_cells,
        observed_total,
        expected_total,
        cells,
    })
}

#[cfg(test)]
mod tests {
    use super::super::ks::ks_uniform;
    use super::*;

    /// Fixed-seed splitmix64 uniform generator for the simulation tests.
    fn splitmix(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Histogram of `n` draws of `sample()` over `bins` equal bins of [0, 1).
    fn histogram(n: usize, bins: usize, mut sample: impl FnMut() -> f64) -> Vec<f64> {
        let mut h = vec![0.0; bins];
        for _ in 0..n {
            h[((sample() * bins as f64) as usize).min(bins - 1)] += 1.0;
        }
        h
    }

    #[test]
    fn hand_example_with_two_dof() {
        // (10−20)²/20 + 0 + (30−20)²/20 = 10 on 2 dof; P(χ²₂ ≥ x) = e^{−x/2} = e^{−5}.
        let t = chi2_gof(&[10.0, 20.0, 30.0], &[20.0, 20.0, 20.0], 0).unwrap();
        assert!((t.statistic - 10.0).abs() < 1e-12);
        assert_eq!(t.dof, 2);
        assert!((t.p_value - (-5.0f64).exp()).abs() < 1e-12);
        assert_eq!((t.pooled_in, t.pooled_out), (0, 0));
    }

    #[test]
    fn matches_r_chisq_test_example() {
        // R ?chisq.test: x <- c(89,37,30,28,2); chisq.test(x, p = c(40,20,20,15,5)/100)
        // → X-squared = 9.9901, df = 4, p-value = 0.04059. (For 4 dof P = e^{−x/2}(1 + x/2).)
        let x = [89.0, 37.0, 30.0, 28.0, 2.0];
        let t = chi2_gof_probs(&x, &[0.40, 0.20, 0.20, 0.15, 0.05], 0).unwrap();
        assert!((t.statistic - 9.9901).abs() < 5e-5, "{}", t.statistic);
        assert_eq!(t.dof, 4);
        let closed = (-0.5 * t.statistic).exp() * (1.0 + 0.5 * t.statistic);
        assert!((t.p_value - closed).abs() < 1e-12 && (t.p_value - 0.04059).abs() < 5e-6);
    }

    #[test]
    fn a_lone_low_cell_joins_the_smallest_unpooled_cell() {
        // Same data, p = (.40,.20,.20,.19,.01): E = (74.4, 37.2, 37.2, 35.34, 1.86). Cell 4
        // (E = 1.86 < 5) merges with cell 3, the smallest other: O = 30, E = 37.2. R, which
        // does not pool, would warn and report df = 4 instead.
        let x = [89.0, 37.0, 30.0, 28.0, 2.0];
        let t = chi2_gof_probs(&x, &[0.40, 0.20, 0.20, 0.19, 0.01], 0).unwrap();
        assert_eq!((t.dof, t.pooled_in, t.pooled_out), (3, 1, 1));
        let merged = t.cells.iter().find(|c| c.members.len() == 2).unwrap();
        assert_eq!(merged.members, vec![3, 4]);
        assert!((merged.expected - 37.2).abs() < 1e-9 && merged.observed == 30.0);
        let by_hand = (89.0f64 - 74.4).powi(2) / 74.4
            + (37.0f64 - 37.2).powi(2) / 37.2
            + (30.0f64 - 37.2).powi(2) / 37.2
            + (30.0f64 - 37.2).powi(2) / 37.2;
        assert!((t.statistic - by_hand).abs() < 1e-9);
    }

    #[test]
    fn pooling_merges_low_cells_in_order_of_expectation() {
        // Low cells sorted by E: idx 5 (1), 1 (2), 3 (2.5) → pool reaches 5.5, closes;
        // then idx 0 (3), 6 (4) → 7 ≥ 5, closes; idx 4 (4.5) is a remainder that joins the
        // last pool. Cells 2 and 7 (E ≥ 5) stay on their own.
        let e = [3.0, 2.0, 50.0, 2.5, 4.5, 1.0, 4.0, 20.0];
        let o = [2.0, 3.0, 48.0, 2.0, 6.0, 0.0, 5.0, 21.0];
        let t = chi2_gof(&o, &e, 0).unwrap();
        let members: Vec<Vec<usize>> = t.cells.iter().map(|c| c.members.clone()).collect();
        assert_eq!(
            members,
            vec![vec![5, 1, 3], vec![0, 6, 4], vec![7], vec![2]]
        );
        assert_eq!((t.pooled_in, t.pooled_out, t.dof), (6, 2, 3));
        assert!(t.cells.iter().all(|c| c.expected >= DEFAULT_MIN_EXPECTED));
        assert!((t.cells[0].expected - 5.5).abs() < 1e-12 && t.cells[0].observed == 5.0);
    }

    #[test]
    fn impossible_and_empty_cells() {
        let t = chi2_gof(&[5.0, 10.0, 0.0, 1.0], &[8.0, 8.0, 0.0, 0.0], 0).unwrap();
        assert_eq!((t.empty_cells, t.impossible_cells), (1, 1));
        assert_eq!((t.statistic, t.p_value), (f64::INFINITY, 0.0));
        assert_eq!(t.cells[0].members, vec![3]);
        assert!(t.diagnostics(5).contains("impossible"));
        // Too few cells for a degree of freedom, mismatched lengths, negative counts.
        assert!(chi2_gof(&[3.0], &[3.0], 0).is_err());
        assert!(chi2_gof(&[3.0, 4.0, 5.0], &[4.0, 4.0, 4.0], 2).is_err());
        assert!(chi2_gof(&[3.0, 4.0], &[4.0], 0).is_err());
        assert!(chi2_gof(&[-1.0, 4.0], &[4.0, 4.0], 0).is_err());
    }

    /// Level for "the test rejects a visibly wrong distribution": its power at these sizes is
    /// essentially 1 (X² ≈ 6500 on 19 dof here), so the margin to this α is enormous.
    const POWER_ALPHA: f64 = 1e-6;
    /// KS level for the null p-values' uniformity (fixed seed, so deterministic; with a random
    /// seed a correct implementation would fail with probability 1e-3).
    const UNIFORMITY_ALPHA: f64 = 1e-3;

    #[test]
    fn rejects_a_visibly_wrong_distribution_and_names_the_worst_cells() {
        // Samples of √U have density 2x; test them against the uniform density on 20 bins.
        let mut u = splitmix(7);
        let h = histogram(20_000, 20, || u().sqrt());
        let t = chi2_gof_probs(&h, &[0.05; 20], 0).unwrap();
        assert!(t.rejects(POWER_ALPHA), "{}", t.diagnostics(5));
        let report = t.diagnostics(3);
        // The first bin (expected 1000, true mass 0.0025·20000 = 50) is the worst offender.
        let first_row = report.lines().nth(3).unwrap();
        assert!(first_row.starts_with("0 "), "{report}");
        // Against the right probabilities ((i+1)² − i²)/400 it is accepted.
        let probs: Vec<f64> = (0..20).map(|i| (2 * i + 1) as f64 / 400.0).collect();
        assert!(!chi2_gof_probs(&h, &probs, 0).unwrap().rejects(0.001));
    }

    #[test]
    fn null_p_values_are_uniform_even_with_pooling() {
        // 300 replicates of 400 samples over 60 bins of a skewed density (many bins with
        // E < 5, so pooling is exercised in every replicate).
        let mut u = splitmix(11);
        let probs: Vec<f64> = (0..60).map(|i| (2 * i + 1) as f64 / 3600.0).collect();
        let mut ps = Vec::new();
        for _ in 0..300 {
            let h = histogram(400, 60, || u().sqrt());
            let t = chi2_gof_probs(&h, &probs, 0).unwrap();
            assert!(t.pooled_in > 0);
            ps.push(t.p_value);
        }
        // Pearson's X² is discrete for small counts, so the p-values are only approximately
        // uniform; the KS test at 1e-3 is loose enough for that and still catches a wrong dof.
        let ks = ks_uniform(&ps).unwrap();
        assert!(ks.p_value > UNIFORMITY_ALPHA, "{ks:?}");
    }
}
