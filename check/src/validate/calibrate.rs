//! `snell validate --calibrate --seeds K`: is the suite's false-alarm rate what its budget
//! says? Runs the suite over K consecutive seeds and reports, per budgeted case, a
//! Kolmogorov–Smirnov test of its p-values against the uniform distribution (what a correct
//! test of a true null gives), and for the whole suite the observed fraction of runs with any
//! failure, with its Clopper–Pearson 95% interval, against the family α.
//!
//! A calibration can be split over machines (`--shard I/N` takes every N-th seed) and joined
//! by `snell merge`: the findings are computed from the per-seed results sorted by seed, so N
//! merged shards give bit for bit what one run gives.

use super::budget::{FAMILY_ALPHA, sidak};
use super::stat;
use super::suite::{Kind, Options, run};
use crate::junit::TestCase;
use crate::provenance::Provenance;
use crate::shard::Shard;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Confidence level of the reported interval on the suite's failure rate, and the family α of
/// the per-case KS tests in the JUnit report (Šidák-shared over the budgeted cases).
const INTERVAL_ALPHA: f64 = 0.05;

/// One case's result in one seed's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct CaseRun {
    pub(crate) id: String,
    pub(crate) p_value: f64,
    pub(crate) pass: bool,
}

/// One seed's run of the suite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedRun {
    pub(crate) seed: u64,
    pub(crate) cases: Vec<CaseRun>,
}

/// What a calibration (or one shard of it) ran: the settings that must agree for shards to be
/// merged, and every seed's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Runs {
    pub(crate) profile: String,
    /// First seed; the calibration covers `first_seed .. first_seed + seeds`.
    pub(crate) first_seed: u64,
    pub(crate) seeds: u64,
    pub(crate) only: Option<String>,
    pub(crate) budget: String,
    /// The budgeted (null-hypothesis) cases, in report order.
    pub(crate) null_cases: Vec<String>,
    pub(crate) shard: Option<Shard>,
    pub runs: Vec<SeedRun>,
}

/// The calibration's findings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    pub(crate) seeds: u64,
    /// Per budgeted case: id, KS statistic D, KS p-value, number of failures.
    pub(crate) cases: Vec<(String, f64, f64, usize)>,
    /// Runs in which at least one case failed.
    pub(crate) failed_runs: u64,
    /// Failures of cases outside the budget (deterministic and power cases): id, count. These
    /// are not false alarms but seed-dependent real failures.
    pub(crate) other_failures: Vec<(String, usize)>,
    pub(crate) interval: (f64, f64),
}

/// The `--json` file of a calibration or of one shard: provenance, the runs, and (for a whole
/// calibration, not a shard) the findings.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CalibrationReport {
    pub provenance: Provenance,
    pub runs: Runs,
    pub calibration: Option<Calibration>,
}

/// Run the suite over the seeds `opts.seed .. opts.seed + k` (those of `shard` only, if given);
/// `progress(i)` is called before the shard's `i`-th seed.
pub fn calibrate_runs(
    opts: &Options,
    k: u64,
    shard: Option<Shard>,
    progress: &dyn Fn(u64),
) -> Result<Runs, String> {
    let null_cases = opts
        .cases()?
        .iter()
        .filter(|d| d.kind == Kind::Null)
        .map(|d| d.id.to_string())
        .collect();
    let mine: Vec<u64> = (0..k)
        .filter(|s| shard.is_none_or(|sh| sh.includes(*s)))
        .collect();
    let mut runs = Vec::with_capacity(mine.len());
    for (i, s) in mine.into_iter().enumerate() {
        progress(i as u64);
        let o = Options {
            seed: opts.seed + s,
            ..opts.clone()
        };
        let r = run(&o, &|_, _| {})?;
        runs.push(SeedRun {
            seed: o.seed,
            cases: r
                .cases
                .iter()
                .map(|c| CaseRun {
                    id: c.id.clone(),
                    p_value: c.p_value,
                    pass: c.pass,
                })
                .collect(),
        });
    }
    Ok(Runs {
        profile: opts.profile.name().to_string(),
        first_seed: opts.seed,
        seeds: k,
        only: opts.only.clone(),
        budget: opts.budget.name().to_string(),
        null_cases,
        shard,
        runs,
    })
}

impl Runs {
    /// The findings, from the runs taken in seed order.
    pub fn findings(&self) -> Calibration {
        let mut runs: Vec<&SeedRun> = self.runs.iter().collect();
        runs.sort_by_key(|r| r.seed);
        let null = &self.null_cases;
        let mut ps: Vec<Vec<f64>> = vec![Vec::new(); null.len()];
        let mut fails = vec![0usize; null.len()];
        let mut failed_runs = 0;
        let mut other: Vec<(String, usize)> = Vec::new();
        for r in runs {
            if r.cases.iter().any(|c| !c.pass) {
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
        let k = self.runs.len() as u64;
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
}

impl Calibration {
    /// JUnit test cases: one per budgeted case, failing when its KS test rejects uniform
    /// p-values at its Šidák share of [`INTERVAL_ALPHA`]; and `suite.failure_rate`, failing when
    /// the whole interval on the suite's failure rate lies above the family α.
    pub fn junit_cases(&self) -> Vec<TestCase> {
        let a = sidak(INTERVAL_ALPHA, self.cases.len());
        let mut v: Vec<TestCase> = self
            .cases
            .iter()
            .map(|(id, d, p, f)| {
                let area = id.split('.').next().unwrap_or(id);
                let mut t = TestCase::new(id, area, 0.0);
                if *p < a {
                    t.failure = Some(format!(
                        "p-values not uniform over {} seeds: KS D {d:.4}, p {p:.3e} < α {a:.3e}; {f} failures",
                        self.seeds
                    ));
                }
                t
            })
            .collect();
        let mut t = TestCase::new("suite.failure_rate", "calibration", 0.0);
        if self.interval.0 > FAMILY_ALPHA {
            t.failure = Some(format!(
                "suite failure rate {}/{} above the budget: interval [{:.4}, {:.4}] > family α {FAMILY_ALPHA}",
                self.failed_runs, self.seeds, self.interval.0, self.interval.1
            ));
        }
        v.push(t);
        v
    }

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
