//! The suite's report: the stdout table and the `--json` file, exactly docs/report-schema.md's schema
//! (`snell_version`, `profile`, `seed`, `duration_s`, `cases[]`, `summary`).

use super::case::Case;
use serde::Serialize;
use snell_core::output::write_atomically;
use std::fmt::Write as _;
use std::path::Path;

#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub snell_version: String,
    pub profile: String,
    pub seed: u64,
    pub duration_s: f64,
    pub cases: Vec<Case>,
    pub summary: Summary,
}

#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub total: usize,
    pub passed: usize,
    pub failed: usize,
    pub family_alpha: f64,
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
    pub fn write_json(&self, path: &Path) -> std::io::Result<()> {
        let text = self.to_json();
        write_atomically(path, |tmp| std::fs::write(tmp, text.as_bytes()))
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
            "\n{} passed, {} failed of {} ({} profile, seed {}, family α = {}, {:.1} s)",
            sm.passed,
            sm.failed,
            sm.total,
            self.profile,
            self.seed,
            sm.family_alpha,
            self.duration_s
        );
        s
    }
}

/// A number in at most 9 characters: fixed for moderate magnitudes, else scientific.
pub fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.6}").chars().take(9).collect::<String>()
    } else {
        format!("{x:.2e}")
    }
}
