//! The suite against the mutant catalogue (`snell validate --mutant NAME`, `--mutants`): each
//! mutant of [`snell_core::mutant`] is injected in turn and the whole selected suite run under it.
//! A mutant is *caught* when at least one case fails; the report names the case with the
//! smallest p-value. The unmodified tracer runs first, and must pass.

use super::case::Case;
use super::suite::{Options, run};
use snell_core::mutant::{self, Mutant};
use std::fmt::Write as _;

/// One row of the catalogue table.
#[derive(Debug, Clone)]
pub struct Row {
    /// `None` for the unmodified tracer.
    pub mutant: Option<Mutant>,
    /// Failed cases, most significant first.
    pub(crate) failed: Vec<Case>,
    pub(crate) cases: usize,
    pub(crate) duration_s: f64,
}

impl Row {
    /// A mutant row passes when something failed; the baseline row when nothing did.
    pub fn ok(&self) -> bool {
        match self.mutant {
            Some(_) => !self.failed.is_empty(),
            None => self.failed.is_empty(),
        }
    }
}

/// Run the suite with `m` injected (restoring the previous selection afterwards, also when the
/// run fails or panics).
pub(crate) fn run_with(
    m: Option<Mutant>,
    opts: &Options,
    progress: &dyn Fn(usize, &str),
) -> Result<Row, String> {
    let report = {
        let _selected = mutant::scoped(m);
        run(opts, progress)
    }?;
    let mut failed: Vec<Case> = report.cases.into_iter().filter(|c| !c.pass).collect();
    failed.sort_by(|a, b| a.p_value.total_cmp(&b.p_value));
    Ok(Row {
        mutant: m,
        failed,
        cases: report.summary.total,
        duration_s: report.duration_s,
    })
}

/// The unmodified tracer, then every mutant in `list`. `progress(row, case, id)`.
pub fn run_catalogue(
    list: &[Mutant],
    opts: &Options,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<Vec<Row>, String> {
    std::iter::once(None)
        .chain(list.iter().copied().map(Some))
        .enumerate()
        .map(|(r, m)| run_with(m, opts, &|i, id| progress(r, i, id)))
        .collect()
}

/// The table: mutant, caught by (the most significant failing case), its p-value, how many
/// cases failed, time, verdict.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<26} {:<40} {:>10} {:>7} {:>7}  verdict",
        "mutant", "caught by", "p-value", "failed", "time"
    );
    for r in rows {
        let name = r.mutant.map_or("(none: unmodified)", |m| m.name());
        let (by, p) = match r.failed.first() {
            Some(c) => (c.id.as_str(), format!("{:.2e}", c.p_value)),
            None => ("-", "-".to_string()),
        };
        let verdict = match (r.mutant, r.ok()) {
            (Some(_), true) => "CAUGHT",
            (Some(_), false) => "MISSED",
            (None, true) => "PASS",
            (None, false) => "FAIL",
        };
        let _ = writeln!(
            s,
            "{name:<26} {by:<40} {p:>10} {:>3}/{:<3} {:>6.1}s  {verdict}",
            r.failed.len(),
            r.cases,
            r.duration_s
        );
    }
    let mutants: Vec<&Row> = rows.iter().filter(|r| r.mutant.is_some()).collect();
    let caught = mutants.iter().filter(|r| r.ok()).count();
    let _ = writeln!(s, "{caught}/{} mutants caught", mutants.len());
    s
}
