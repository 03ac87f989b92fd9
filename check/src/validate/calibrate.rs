//! `snell validate --calibrate --seeds K`: is the suite's false-alarm rate what its budget
//! says? Runs the suite over K consecutive seeds and reports, per budgeted case, a
//! Kolmogorov–Smirnov test of its p-values against the uniform distribution (what a correct
//! test of a true null gives), and for the whole suite the observed fraction of runs with any
//! failure, with its Clopper–Pearson 95% interval, against the family α.

use super::budget::FAMILY_ALPHA;
use super::stat;
use super::suite::{Kind, Options, run, select};
use std::fmt::Write as _;

/// Confidence level of the reported interval on the suite's failure rate.
const INTERVAL_ALPHA: f64 = 0.05;

/// The calibration's findings.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub seeds: u64,
    /// Per budgeted case: id, KS statistic D, KS p-value, number of failures.
    pub cases: Vec<(String, f64, f64, usize)>,
    /// Runs in which at least one case failed.
    pub failed_runs: u64,
    /// Failures of cases outside the budget (deterministic and power cases): id, count. These
    /// are not false alarms but seed-dependent real failures.
    pub other_failures: Vec<(String, usize)>,
    pub interval: (f64, f64),
}

/// Run the suite over seeds `opts.seed .. opts.seed + k`.
pub fn calibrate(opts: &Options, k: u64, progress: &dyn Fn(u64)) -> Calibration {
    let defs = select(opts.profile, opts.only.as_deref());
    let null: Vec<&str> = defs
        .iter()
        .filter(|d| d.kind == Kind::Null)
        .map(|d| d.id)
        .collect();
    let mut ps: Vec<Vec<f64>> = vec![Vec::new(); null.len()];
    let mut fails = vec![0usize; null.len()];
    let mut failed_runs = 0;
    let mut other: Vec<(String, usize)> = Vec::new();
    for s in 0..k {
        progress(s);
        let o = Options {
            seed: opts.seed + s,
            ..opts.clone()
        };
        let r = run(&o, &|_, _| {});
        if !r.all_passed() {
            failed_runs += 1;
        }
        for c in &r.cases {
            if let Some(i) = null.iter().position(|id| *id == c.id) {
                ps[i].push(c.p_value);
                fails[i] += usize::from(!c.pass);
            } else if !c.pass {
                match other.iter_mut().find(|o| o.0 == c.id) {
                    Some(o) => o.1 += 1,
                    None => other.push((c.id.clone(), 1)),
                }
            }
        }
    }
    let cases = null
        .iter()
        .zip(ps.iter().zip(&fails))
        .map(|(id, (p, f))| {
            let (d, pv) = stat::ks_uniform(p);
            (id.to_string(), d, pv, *f)
        })
        .collect();
    Calibration {
        seeds: k,
        cases,
        failed_runs,
        other_failures: other,
        interval: stat::clopper_pearson(failed_runs, k, INTERVAL_ALPHA),
    }
}

impl Calibration {
    pub fn table(&self) -> String {
        let mut s = String::new();
        let w = self.cases.iter().map(|c| c.0.len()).max().unwrap_or(4);
        let _ = writeln!(
            s,
            "{:<w$}  {:>7}  {:>9}  {:>8}",
            "case (p-values vs uniform)", "KS D", "KS p", "failures"
        );
        for (id, d, p, f) in &self.cases {
            let _ = writeln!(s, "{id:<w$}  {d:>7.4}  {p:>9.4}  {f:>8}");
        }
        for (id, f) in &self.other_failures {
            let _ = writeln!(
                s,
                "{id:<w$}  {:>7}  {:>9}  {f:>8}  (not budgeted)",
                "-", "-"
            );
        }
        let rate = self.failed_runs as f64 / self.seeds as f64;
        let _ = writeln!(
            s,
            "\nsuite failure rate {}/{} = {rate:.4}, Clopper–Pearson {:.0}% interval [{:.4}, {:.4}]; \
             budget family α = {FAMILY_ALPHA} ({})",
            self.failed_runs,
            self.seeds,
            100.0 * (1.0 - INTERVAL_ALPHA),
            self.interval.0,
            self.interval.1,
            if self.interval.0 <= FAMILY_ALPHA {
                "consistent with the budget"
            } else {
                "ABOVE the budget"
            }
        );
        s
    }
}
