//! Statistics for validating Monte Carlo estimators against exact oracles.
//!
//! Modelled on Mitsuba 3's statistical test library (`chi2.py`: χ² goodness of fit with pooled
//! cells and the Šidák correction; z-tests against variance images; diagnostics on failure).
//! All arithmetic is f64; p-values are computed from their small tail directly, so they keep
//! relative precision far below any α a suite uses.
//!
//! | file | what |
//! |---|---|
//! | [`moments`] | running mean / variance (Welford, mergeable) |
//! | [`ztest`] | one-sample z-test; pooled z-test over cells (bias and Σz²) |
//! | [`ttest`] | Student one-sample and Welch two-sample t-tests |
//! | [`binomial`] | binomial pmf/tails (Loader), exact two-sided binomial test |
//! | [`interval`] | Clopper–Pearson and Wilson intervals for a proportion |
//! | [`chi2`] | χ² goodness of fit with pooling of cells whose expected count is < 5 |
//! | [`multiple`] | family budget (Šidák, Bonferroni), Holm and Holm–Šidák step-down |
//! | [`regression`] | log–log least squares of error on sample count; slope CI checks |
//! | [`ks`] | one-sample Kolmogorov–Smirnov test against Uniform(0, 1) |
//! | [`special`] | normal, t and χ² tails and quantiles used by all of the above |
//! | [`error`] | [`StatsError`], returned instead of panicking on bad input |
//!
//! # Conventions
//! * Results are plain `Copy` structs with `statistic`/`p_value` fields (the χ² result and
//!   Holm's are `Clone` only: they carry per-cell vectors). Every test result has
//!   `rejects(alpha)`, which is `p_value < alpha`.
//! * p-values are two-sided unless the test is one-sided by nature (χ² and KS upper tails).
//! * Zero variances are handled explicitly, never by dividing by zero: zero difference with
//!   zero variance is no evidence (statistic 0, p = 1); a nonzero difference with zero
//!   variance is certain disagreement (statistic ±∞, p = 0).
//! * Bad input (NaN, negative variance, empty slice, mismatched lengths, too few samples or
//!   degrees of freedom) is an `Err(StatsError)` naming the argument, never a panic or a NaN.
//!
//! # Choosing a test (for the validation suite)
//! * An estimate with a standard error from many samples (≳ 30) against an exact value:
//!   [`z_test`]. From few samples: [`t_test_one_sample`] / [`t_test_from_moments`].
//! * Many pixels at once: [`pooled_z_test`] with one [`ZCell`] per pixel — its bias statistic
//!   catches a small shared offset, its Σz² catches scattered errors; `p_value()` combines
//!   the two. For Bernoulli-like samples (coverage, visibility) give each cell the *null*
//!   variance `oracle·(1−oracle)/n` rather than its sample variance (see [`ztest`]).
//! * A count of events with an exact probability (reflect vs. refract): [`binomial_test`].
//! * A sampled direction/position against an exact density: [`chi2_gof_probs`] on a
//!   histogram, printing [`Chi2Test::diagnostics`] on failure.
//! * Convergence rates: [`loglog_fit`] and [`LinearFit::slope_check`].
//! * The suite's budget: `FamilyBudget::new(0.01, cases).sidak()` per case; calibration over
//!   seeds: [`ks_uniform`] of each case's p-values, and the observed failure count against
//!   [`FamilyBudget::family_rate`] with [`binomial_test`] / [`clopper_pearson`].

pub mod binomial;
pub mod chi2;
pub mod error;
pub mod interval;
pub mod ks;
pub mod moments;
pub mod multiple;
pub mod regression;
pub mod special;
pub mod ttest;
pub mod ztest;

pub use binomial::{BinomialTest, binomial_cdf, binomial_ln_pmf, binomial_sf, binomial_test};
pub use chi2::{
    Chi2Cell, Chi2Test, DEFAULT_MIN_EXPECTED, chi2_gof, chi2_gof_pooled, chi2_gof_probs,
};
pub use error::StatsError;
pub use interval::{Interval, clopper_pearson, wilson};
pub use ks::{KS_EXACT_MAX_N, KsMethod, KsTest, ks_p_value, ks_uniform};
pub use moments::RunningMoments;
pub use multiple::{FamilyBudget, HolmResult, StepDown, holm};
pub use regression::{LinearFit, SlopeCheck, linear_fit, loglog_fit};
pub use special::{
    beta_reg, chi2_sf, normal_two_sided_p, normal_upper_quantile, t_two_sided_p, t_upper_quantile,
};
pub use ttest::{
    TTest, t_test_from_moments, t_test_one_sample, welch_t_test, welch_t_test_from_moments,
};
pub use ztest::{PooledZTest, ZCell, ZTest, pooled_z_test, z_test};
