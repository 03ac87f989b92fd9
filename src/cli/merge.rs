//! `snell merge PART.json… -o ALL.json [--junit FILE] [--html FILE]`: join the shards of a
//! calibration (`validate --calibrate --shard I/N --json PART.json`) or of a fixtures check
//! (`fixtures check --shard I/N --json PART.json`) into exactly what one unsharded run
//! reports. A missing, duplicated or foreign part is an error naming it (exit 2).

use super::{CliError, provenance};
use clap::Args;
use snell_check::merge::{calibration_html, merge};
use snell_core::output::write_atomically;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts: every shard's `--json` file (all calibrations or all fixtures checks), each
    /// shard once, in any order.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// The joined JSON report.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the joined JUnit XML report.
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Also write the joined report as an HTML page.
    #[arg(long)]
    pub html: Option<PathBuf>,
}

pub fn run(a: MergeArgs) -> Result<(), CliError> {
    if a.parts.contains(&a.output) {
        return Err(CliError::Input(format!(
            "-o {}: would replace one of the parts",
            a.output.display()
        )));
    }
    if is_fixtures_report(&a.parts[0]) {
        if a.html.is_some() {
            return Err(CliError::Input(
                "--html: a fixtures check has no HTML report (use --junit)".into(),
            ));
        }
        let r = snell_check::fixtures::check::merge(&a.parts, provenance())?;
        snell_check::fixtures::check::finish_merged(&r, &a.output, a.junit.as_deref())?;
        return Ok(());
    }
    let r = merge(&a.parts, provenance())?;
    let c = r.calibration.as_ref().expect("merge computes the findings");
    print!("{}", c.table());
    snell_check::json::write_json(&a.output, &r)?;
    if let Some(p) = &a.junit {
        snell_check::junit::write(
            p,
            "snell validate --calibrate",
            &r.provenance,
            &c.junit_cases(),
        )?;
    }
    if let Some(p) = &a.html {
        let page = calibration_html(&r);
        write_atomically(p, |w| std::io::Write::write_all(w, page.as_bytes()))
            .map_err(|e| CliError::Input(format!("cannot write {}: {e}", p.display())))?;
    }
    Ok(())
}

/// Whether a part is a `fixtures check --json` report (it has `rows`), not a calibration's.
fn is_fixtures_report(p: &std::path::Path) -> bool {
    std::fs::read(p)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|v| v.get("rows").is_some())
}
