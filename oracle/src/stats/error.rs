//! The error type shared by every test in [`crate::stats`].
//!
//! A statistical test refuses input on which its answer would be meaningless (too few samples,
//! a probability outside `[0, 1]`, a NaN) with a [`StatsError`] instead of a panic or a silent
//! NaN p-value, so a validation suite can report *why* a case could not be judged.

use std::fmt;

/// Why a statistical routine refused its input.
#[derive(Debug, Clone, PartialEq)]
pub enum StatsError {
    /// Fewer observations than the routine needs (e.g. a t-test on one sample).
    TooFew {
        /// What was counted ("samples", "cells", "points", ...).
        what: &'static str,
        /// The minimum the routine needs.
        needed: usize,
        /// How many it was given.
        got: usize,
    },
    /// Two inputs that must be paired element by element have different lengths.
    LengthMismatch {
        /// Length of the first input.
        left: usize,
        /// Length of the second input.
        right: usize,
    },
    /// A value outside the routine's domain: NaN, infinite, negative where a variance or count
    /// is expected, a probability outside `[0, 1]`, and so on.
    Invalid {
        /// Which argument (with an index where one applies, e.g. `"expected[3]"`).
        what: String,
        /// The offending value.
        value: f64,
        /// The rule it broke, e.g. `"must be finite and >= 0"`.
        rule: &'static str,
    },
}

impl StatsError {
    /// Shorthand for [`StatsError::Invalid`].
    pub fn invalid(what: impl Into<String>, value: f64, rule: &'static str) -> Self {
        StatsError::Invalid {
            what: what.into(),
            value,
            rule,
        }
    }
}

impl fmt::Display for StatsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StatsError::TooFew { what, needed, got } => {
                write!(f, "need at least {needed} {what}, got {got}")
            }
            StatsError::LengthMismatch { left, right } => {
                write!(f, "paired inputs differ in length ({left} vs {right})")
            }
            StatsError::Invalid { what, value, rule } => {
                write!(f, "{what} = {value} is invalid: {rule}")
            }
        }
    }
}

impl std::error::Error for StatsError {}

/// Checks that `x` is finite, naming it `what` in the error.
pub(crate) fn finite(what: &str, x: f64) -> Result<f64, StatsError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(StatsError::invalid(what, x, "must be finite"))
    }
}

/// Checks that `x` is finite and non-negative, naming it `what` in the error.
pub(crate) fn finite_nonneg(what: &str, x: f64) -> Result<f64, StatsError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(StatsError::invalid(what, x, "must be finite and >= 0"))
    }
}

/// Checks that `x` is a probability in `[0, 1]`.
pub(crate) fn probability(what: &str, x: f64) -> Result<f64, StatsError> {
    if (0.0..=1.0).contains(&x) {
        Ok(x)
    } else {
        Err(StatsError::invalid(
            what,
            x,
            "must be a probability in [0, 1]",
        ))
    }
}

/// Checks that `x` is a significance level / tail probability strictly inside `(0, 1)`.
pub(crate) fn open_unit(what: &str, x: f64) -> Result<f64, StatsError> {
    if x > 0.0 && x < 1.0 {
        Ok(x)
    } else {
        Err(StatsError::invalid(
            what,
            x,
            "must lie strictly between 0 and 1",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validators_accept_the_domain_and_reject_outside_it() {
        assert_eq!(finite("x", 1.5), Ok(1.5));
        assert!(finite("x", f64::NAN).is_err());
        assert!(finite_nonneg("v", -1e-300).is_err());
        assert_eq!(finite_nonneg("v", 0.0), Ok(0.0));
        assert!(probability("p", 1.0 + 1e-15).is_err());
        assert_eq!(probability("p", 1.0), Ok(1.0));
        assert!(open_unit("alpha", 0.0).is_err());
        assert!(open_unit("alpha", 1.0).is_err());
        assert_eq!(open_unit("alpha", 0.05), Ok(0.05));
    }

    #[test]
    fn display_names_the_argument_and_the_rule() {
        let e = StatsError::invalid("expected[3]", -2.0, "must be finite and >= 0");
        assert_eq!(
            e.to_string(),
            "expected[3] = -2 is invalid: must be finite and >= 0"
        );
        let t = StatsError::TooFew {
            what: "samples",
            needed: 2,
            got: 1,
        };
        assert_eq!(t.to_string(), "need at least 2 samples, got 1");
    }
}
