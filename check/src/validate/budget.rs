//! The suite's false-alarm budget (docs/validation.md, `family_alpha` in docs/report-schema.md): the family-wise α of the
//! whole suite is fixed once and divided among the statistical cases that run, by Šidák's
//! correction, so the probability that a correct tracer fails any case is at most α.

/// Family-wise false-alarm probability of one suite run.
pub const FAMILY_ALPHA: f64 = 0.01;

/// Per-case α for `m` independent tests sharing `family`:
/// `α = 1 − (1 − α_family)^{1/m}` (Šidák 1967), so that `1 − (1 − α)^m = α_family` exactly.
/// Cases use independent seeds, so independence holds; under dependence Šidák is still valid
/// for the positively dependent tests used here and never below Bonferroni's `α_family/m`.
/// (The formula lives in `snell_oracle::stats::FamilyBudget`.)
pub fn sidak(family: f64, m: usize) -> f64 {
    snell_oracle::stats::FamilyBudget::new(family, m.max(1))
        .expect("0 < family α < 1")
        .sidak()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sidak_recomposes_to_the_family_and_beats_bonferroni() {
        for m in [1usize, 2, 10, 40] {
            let a = sidak(FAMILY_ALPHA, m);
            let family = 1.0 - (1.0 - a).powi(m as i32);
            // Recomposing with powi rounds m times: allow a few ulps per factor.
            assert!((family - FAMILY_ALPHA).abs() < 1e-14 * m as f64);
            assert!(a >= FAMILY_ALPHA / m as f64);
        }
    }
}
