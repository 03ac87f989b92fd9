//! One validation case's result: exactly the `cases[]` object of docs/report-schema.md, plus
//! material for the HTML page (a convergence plot, image panels) that the JSON leaves out.

use super::stat;
use serde::{Deserialize, Serialize};

/// Test names used in the report's `test` field.
pub(crate) mod test {
    /// Two-sided z-test of `estimate` against `oracle` with standard error `stderr`.
    pub(crate) const Z: &str = "z";
    /// Pooled z-test: the mean over many pixels of `estimate − oracle`, standard error from
    /// the spread between pixels.
    pub(crate) const POOLED_Z: &str = "pooled_z";
    /// Šidák-combined per-pixel t-tests over independent replicate renders: `statistic` is
    /// the largest |t|, `p_value` is `1 − (1 − p_min)^P`.
    pub(crate) const PER_PIXEL_T: &str = "per_pixel_t";
    /// Exact two-sided binomial test of a count against a probability.
    pub(crate) const BINOMIAL: &str = "binomial";
    /// Deterministic comparison: `statistic` is the error, the case passes when it is within
    /// the named tolerance. No randomness, so no α (`alpha` is 0).
    pub(crate) const TOLERANCE: &str = "tolerance";
    /// Log–log regression slope with a t confidence interval at level `1 − alpha`: passes when
    /// the interval contains the theoretical slope (`oracle`) and excludes the rival theory.
    pub(crate) const SLOPE_CI: &str = "slope_ci";
    /// A known-biased estimator must be shown biased: passes when the z-test *rejects* at
    /// `alpha` (a power check, not a false-alarm test).
    pub(crate) const BIAS_SHOWN: &str = "bias_shown";
}

/// A case's result. Field order and names are docs/report-schema.md's, with `note` added last.
/// It reads back from its JSON (for `snell merge`) with every non-finite figure as NaN.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Case {
    pub id: String,
    pub area: String,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub(crate) oracle: f64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub estimate: f64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub stderr: f64,
    pub test: String,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub statistic: f64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub p_value: f64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub alpha: f64,
    pub pass: bool,
    pub samples: u64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub time_s: f64,
    /// One line of context (the table's note column): tolerances, rival theories, NaN counts.
    pub note: String,
    #[serde(skip)]
    pub(crate) plot: Option<Plot>,
    #[serde(skip)]
    pub(crate) panels: Vec<Panel>,
}

pub(crate) use crate::plot::{Plot, Series};

/// Three grey images of one size: the render, the oracle, and (drawn from them) the difference.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// Row-major, top row first.
    pub(crate) render: Vec<f64>,
    pub(crate) oracle: Vec<f64>,
}

impl Case {
    fn blank(test: &str) -> Case {
        Case {
            id: String::new(),
            area: String::new(),
            oracle: 0.0,
            estimate: 0.0,
            stderr: 0.0,
            test: test.to_string(),
            statistic: 0.0,
            p_value: 1.0,
            alpha: 0.0,
            pass: false,
            samples: 0,
            time_s: 0.0,
            note: String::new(),
            plot: None,
            panels: Vec::new(),
        }
    }

    /// Two-sided z-test at level `alpha`; `test` is [`test::Z`] or [`test::POOLED_Z`].
    pub(crate) fn z(test: &str, oracle: f64, estimate: f64, stderr: f64, alpha: f64) -> Case {
        let z = (estimate - oracle) / stderr;
        let p = stat::normal_two_sided_p(z);
        Case {
            oracle,
            estimate,
            stderr,
            statistic: z,
            p_value: p,
            alpha,
            pass: p >= alpha,
            ..Case::blank(test)
        }
    }

    /// Exact binomial test of `k` of `n` against `p0`.
    pub(crate) fn binomial(p0: f64, k: u64, n: u64, alpha: f64) -> Case {
        let est = k as f64 / n as f64;
        let se = (p0 * (1.0 - p0) / n as f64).sqrt();
        let p = stat::binomial_two_sided_p(k, n, p0);
        Case {
            oracle: p0,
            estimate: est,
            stderr: se,
            statistic: (est - p0) / se,
            p_value: p,
            alpha,
            pass: p >= alpha,
            samples: n,
            ..Case::blank(test::BINOMIAL)
        }
    }

    /// Deterministic comparison: `error` (the statistic) must not exceed `tolerance`.
    pub(crate) fn tolerance(oracle: f64, estimate: f64, error: f64, tolerance: f64) -> Case {
        let pass = error <= tolerance && error.is_finite();
        Case {
            oracle,
            estimate,
            stderr: 0.0,
            statistic: error,
            p_value: if pass { 1.0 } else { 0.0 },
            pass,
            note: format!("tolerance {tolerance:.1e}"),
            ..Case::blank(test::TOLERANCE)
        }
    }

    /// A result whose fields the caller fills in (for composite tests).
    pub(crate) fn custom(test: &str) -> Case {
        Case::blank(test)
    }

    pub(crate) fn samples(mut self, n: u64) -> Case {
        self.samples = n;
        self
    }

    pub(crate) fn note(mut self, s: impl Into<String>) -> Case {
        let s = s.into();
        self.note = if self.note.is_empty() {
            s
        } else {
            format!("{s}; {}", self.note)
        };
        self
    }

    pub(crate) fn plot(mut self, p: Plot) -> Case {
        self.plot = Some(p);
        self
    }

    pub(crate) fn panel(mut self, p: Panel) -> Case {
        self.panels.push(p);
        self
    }
}
