//! The suite's report: the stdout table, the `--json` file (docs/report-schema.md's schema:
//! `snell_version`, `profile`, `seed`, `duration_s`, `cases[]`, `summary`; plus `provenance` and
//! each case's `note`) and the `--junit` file.

use super::case::Case;
use crate::junit::TestCase;
use crate::provenance::Provenance;
use serde::{Deserialize, Serialize};
use snell_core::output::{WriteError, write_atomically};
use std::fmt::Write as _;
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    pub(crate) snell_version: String,
    pub(crate) profile: String,
    pub(crate) seed: u64,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub(crate) duration_s: f64,
    /// Who made this report, from what and how (the mutant, if one was injected).
    pub provenance: Provenance,
    pub cases: Vec<Case>,
    pub summary: Summary,
    /// `snell conformance` only: which export, renderer and shard the report is of (absent
    /// from `snell validate`'s reports).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conformance: Option<crate::conformance::part::ConformanceRun>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    pub total: usize,
    pub(crate) passed: usize,
    pub failed: usize,
    #[serde(deserialize_with = "crate::json::f64_or_nan")]
    pub family_alpha: f64,
    /// Over which cases `family_alpha` is shared: `profile` (every budgeted case of the
    /// profile, so `--only` changes no verdict) or `selected`.
    pub(crate) budget: String,
}

impl Report {
    pub fn all_passed(&self) -> bool {
        self.summary.failed == 0
    }

    /// The JSON text (pretty-printed).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("report serialises")
    }

    /// Write the JSON report atomically.
    pub fn write_json(&self, path: &Path) -> Result<(), WriteError> {
        let text = self.to_json();
        write_atomically(path, |w| std::io::Write::write_all(w, text.as_bytes()))
    }

    /// The JUnit test cases.
    pub fn junit_cases(&self) -> Vec<TestCase> {
        self.cases
            .iter()
            .map(|c| {
                let mut t = TestCase::new(&c.id, &c.area, c.time_s);
                if !c.pass {
                    t.failure = Some(format!(
                        "{} test: statistic {}, p {}, α {}; oracle {}, estimate {} ± {}{}",
                        c.test,
                        num(c.statistic),
                        num(c.p_value),
                        num(c.alpha),
                        num(c.oracle),
                        num(c.estimate),
                        num(c.stderr),
                        if c.note.is_empty() {
                            String::new()
                        } else {
                            format!("; {}", c.note)
                        }
                    ));
                }
                t
            })
            .collect()
    }

    /// The table printed on stdout: case, oracle, estimate ± stderr, statistic, verdict, time.
    pub fn table(&self) -> String {
        let w = self
            .cases
            .iter()
            .map(|c| c.id.len())
            .max()
            .unwrap_or(4)
            .max(4);
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{:<w$}  {:>12}  {:>25}  {:<11} {:>10}  {:>9}  {:<4}  {:>6}",
            "case", "oracle", "estimate ± stderr", "test", "statistic", "p", "", "time"
        );
        for c in &self.cases {
            let est = if c.stderr > 0.0 {
                format!("{} ± {}", num(c.estimate), num(c.stderr))
            } else {
                num(c.estimate)
            };
            let _ = writeln!(
                s,
                "{:<w$}  {:>12}  {:>25}  {:<11} {:>10}  {:>9}  {:<4}  {:>5.2}s{}",
                c.id,
                num(c.oracle),
                est,
                c.test,
                num(c.statistic),
                num(c.p_value),
                if c.pass { "PASS" } else { "FAIL" },
                c.time_s,
                if c.note.is_empty() {
                    String::new()
                } else {
                    format!("  {}", c.note)
                }
            );
        }
        let sm = &self.summary;
        let _ = writeln!(
            s,
            "\n{} passed, {} failed of {} ({} profile, seed {}, family α = {} over the {}, {:.1} s){}",
            sm.passed,
            sm.failed,
            sm.total,
            self.profile,
            self.seed,
            sm.family_alpha,
            if sm.budget == "selected" {
                "selected cases"
            } else {
                "whole profile"
            },
            self.duration_s,
            self.provenance
                .mutant
                .as_ref()
                .map(|m| format!(
                    "\nmutant {m} injected: this is a report of a deliberately broken tracer"
                ))
                .unwrap_or_default()
        );
        s
    }
}

/// A number in at most 9 characters: fixed for moderate magnitudes, else scientific.
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.6}").chars().take(9).collect::<String>()
    } else {
        format!("{x:.2e}")
    }
}
