//! Multiple-test correction: one false-alarm budget for a whole validation suite.
//!
//! A suite of `m` tests each run at level `a` raises a false alarm with probability
//! `1 − (1 − a)^m` when all nulls hold and the tests are independent. snell fixes the
//! *family* level (`family_alpha` = 0.01 for `snell validate`) and divides it among cases:
//!
//! * **Šidák** (1967): `a = 1 − (1 − α)^{1/m}`, exact for independent tests (and conservative
//!   for positively dependent ones); computed as `−expm1(ln1p(−α)/m)` so tiny levels keep
//!   their digits. This is the correction Mitsuba 3's `chi2.py` applies (`test_count`).
//! * **Bonferroni**: `a = α/m`, valid under any dependence, slightly smaller than Šidák's.
//! * **Holm** (1979) step-down, uniformly more powerful than Bonferroni with the same
//!   guarantee: sort the p-values `p_(1) ≤ … ≤ p_(m)`, reject `H_(1), …, H_(j)` where `j` is the
//!   last index before the first `p_(i)` that fails `p_(i) < α/(m − i + 1)`. The
//!   **Holm–Šidák** variant uses `1 − (1 − α)^{1/(m−i+1)}` in place of `α/(m − i + 1)`.
//!   Adjusted p-values (reject ⇔ adjusted `< α`): `p̃_(i) = max_{j≤i} min(1, (m−j+1)·p_(j))`,
//!   resp. `max_{j≤i} 1 − (1 − p_(j))^{m−j+1}` (Wright 1992, "Adjusted p-values for
//!   simultaneous inference", *Biometrics* 48).
//!
//! Convention as everywhere in [`crate::stats`]: reject when `p < threshold` (Holm writes `≤`;
//! for continuous p-values the two agree with probability 1).

use super::error::{StatsError, open_unit};

/// A family-wise false-alarm budget `family_alpha` shared by `n_tests` tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyBudget {
    /// Probability that the whole family raises at least one false alarm.
    pub family_alpha: f64,
    /// Number of tests sharing it.
    pub n_tests: usize,
}

impl FamilyBudget {
    /// A budget; errors unless `0 < family_alpha < 1` and `n_tests ≥ 1`.
    pub fn new(family_alpha: f64, n_tests: usize) -> Result<Self, StatsError> {
        open_unit("family_alpha", family_alpha)?;
        if n_tests == 0 {
            return Err(StatsError::TooFew {
                what: "tests",
                needed: 1,
                got: 0,
            });
        }
        Ok(FamilyBudget {
            family_alpha,
            n_tests,
        })
    }

    /// Šidák per-test level `1 − (1 − α)^{1/m}`.
    pub fn sidak(&self) -> f64 {
        -((-self.family_alpha).ln_1p() / self.n_tests as f64).exp_m1()
    }

    /// Bonferroni per-test level `α/m`.
    pub fn bonferroni(&self) -> f64 {
        self.family_alpha / self.n_tests as f64
    }

    /// Family-wise false-alarm probability `1 − (1 − a)^m` of `n_tests` independent tests each
    /// at level `per_test_alpha` (the inverse of [`sidak`](Self::sidak)); what a calibration
    /// run's observed suite failure rate should be compared with.
    pub fn family_rate(&self, per_test_alpha: f64) -> f64 {
        -((-per_test_alpha).ln_1p() * self.n_tests as f64).exp_m1()
    }
}

/// Which per-step threshold a step-down procedure uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepDown {
    /// Holm's `α/(m − i + 1)`.
    Holm,
    /// Holm–Šidák's `1 − (1 − α)^{1/(m−i+1)}`.
    HolmSidak,
}

/// The result of [`holm`]: one entry per input p-value, in input order.
#[derive(Debug, Clone, PartialEq)]
pub struct HolmResult {
    /// Whether each hypothesis is rejected.
    pub rejected: Vec<bool>,
    /// Adjusted p-values (reject ⇔ adjusted `< family_alpha`).
    pub adjusted: Vec<f64>,
    /// Number rejected.
    pub n_rejected: usize,
}

/// Holm's step-down procedure (or Holm–Šidák, per `method`) over `p_values` at family level
/// `family_alpha`. Errors on an empty list, a p-value outside `[0, 1]`, or an invalid level.
pub fn holm(
    p_values: &[f64],
    family_alpha: f64,
    method: StepDown,
) -> Result<HolmResult, StatsError> {
    open_unit("family_alpha", family_alpha)?;
    if p_values.is_empty() {
        return Err(StatsError::TooFew {
            what: "p-values",
            needed: 1,
            got: 0,
        });
    }
    for (i, &p) in p_values.iter().enumerate() {
        if !(0.0..=1.0).contains(&p) {
            return Err(StatsError::invalid(
                format!("p_values[{i}]"),
                p,
                "must be a probability in [0, 1]",
            ));
        }
    }
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p_values[a].total_cmp(&p_values[b]).then(a.cmp(&b)));
    let mut rejected = vec![false; m];
    let mut adjusted = vec![0.0; m];
    let (mut running_max, mut stepping) = (0.0f64, true);
    let mut n_rejected = 0;
    for (rank, &i) in order.iter().enumerate() {
        let remaining = (m - rank) as f64;
        let p = p_values[i];
        let (threshold, adj) = match method {
            StepDown::Holm => (family_alpha / remaining, (remaining * p).min(1.0)),
            StepDown::HolmSidak => (
                -((-family_alpha).ln_1p() / remaining).exp_m1(),
                -((-p).ln_1p() * remaining).exp_m1(),
            ),
        };
        running_max = running_max.max(adj);
        adjusted[i] = running_max;
        stepping = stepping && p < threshold;
        if stepping {
            rejected[i] = true;
            n_rejected += 1;
        }
    }
    Ok(HolmResult {
        rejected,
        adjusted,
        n_rejected,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sidak_and_bonferroni_for_the_suite_budget() {
        // α = 0.01 over 40 cases: 1 − 0.99^{1/40} = 2.512562…e-4 (direct powf as second method).
        let b = FamilyBudget::new(0.01, 40).unwrap();
        let direct = 1.0 - 0.99f64.powf(1.0 / 40.0);
        assert!((b.sidak() - direct).abs() < 1e-15);
        assert!((b.sidak() - 2.5125e-4).abs() < 1e-7);
        assert_eq!(b.bonferroni(), 0.01 / 40.0);
        assert!(b.sidak() > b.bonferroni());
        assert!((b.family_rate(b.sidak()) - 0.01).abs() < 1e-15);
        // A tiny budget keeps its digits (naive 1 − (1 − α)^{1/m} would lose ~6 of them).
        let tiny = FamilyBudget::new(1e-12, 1000).unwrap();
        assert!((tiny.sidak() / 1e-15 - 1.0).abs() < 1e-9);
        assert!(FamilyBudget::new(0.0, 3).is_err() && FamilyBudget::new(0.01, 0).is_err());
    }

    #[test]
    fn holm_steps_down_and_stops_at_the_first_failure() {
        // Sorted: 0.005 < 0.05/4 ✓, 0.01 < 0.05/3 ✓, 0.03 ≮ 0.05/2 → stop; 0.04 is not
        // rejected although 0.04 < 0.05/1.
        let p = [0.01, 0.04, 0.03, 0.005];
        let r = holm(&p, 0.05, StepDown::Holm).unwrap();
        assert_eq!(r.rejected, vec![true, false, false, true]);
        assert_eq!(r.n_rejected, 2);
        // Adjusted: 4·0.005 = 0.02, 3·0.01 = 0.03, max(0.03, 2·0.03) = 0.06, max(0.06, 0.04).
        let want = [0.03, 0.06, 0.06, 0.02];
        for (a, w) in r.adjusted.iter().zip(want) {
            assert!((a - w).abs() < 1e-15);
        }
        for (rej, adj) in r.rejected.iter().zip(&r.adjusted) {
            assert_eq!(*rej, *adj < 0.05);
        }
    }

    #[test]
    fn holm_rejects_what_bonferroni_misses() {
        // Bonferroni (0.0125) rejects only 0.005 and 0.01; Holm steps through all four.
        let p = [0.01, 0.04, 0.02, 0.005];
        let r = holm(&p, 0.05, StepDown::Holm).unwrap();
        assert_eq!(r.rejected, vec![true; 4]);
        let bonf = FamilyBudget::new(0.05, 4).unwrap().bonferroni();
        assert_eq!(p.iter().filter(|&&x| x < bonf).count(), 2);
    }

    #[test]
    fn holm_sidak_is_slightly_more_liberal() {
        // 0.0127 fails Holm's 0.05/4 = 0.0125 but passes Šidák's 1 − 0.95^{1/4} = 0.012741.
        let p = [0.0127, 0.2, 0.3, 0.4];
        assert_eq!(holm(&p, 0.05, StepDown::Holm).unwrap().n_rejected, 0);
        let hs = holm(&p, 0.05, StepDown::HolmSidak).unwrap();
        assert_eq!(hs.rejected, vec![true, false, false, false]);
        assert!((hs.adjusted[0] - (1.0 - (1.0f64 - 0.0127).powi(4))).abs() < 1e-15);
        assert!(holm(&[], 0.05, StepDown::Holm).is_err());
        assert!(holm(&[1.2], 0.05, StepDown::Holm).is_err());
    }
}
