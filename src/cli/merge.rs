//! `snell merge PART.json… -o ALL.json [--junit FILE] [--html FILE]`: join the shards of a
//! calibration (`validate --calibrate --shard I/N --json PART.json`) or of a fixtures check
//! (`fixtures check --shard I/N --json PART.json`) into exactly what one unsharded run
//! reports. A missing, duplicated or foreign part is an error naming it (exit 2).

use super::{CliError, provenance};
use clap::Args;
use snell_check::merge::{calibration_html, merge};
use snell_core::output::{Staged, WriteError, refuse_overwrite};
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
    let inputs: Vec<(&str, &std::path::Path)> =
        a.parts.iter().map(|p| ("PART", p.as_path())).collect();
    let outputs: Vec<(&str, &std::path::Path)> = [
        ("-o", Some(a.output.as_path())),
        ("--junit", a.junit.as_deref()),
        ("--html", a.html.as_deref()),
    ]
    .into_iter()
    .filter_map(|(t, p)| p.map(|p| (t, p)))
    .collect();
    refuse_overwrite(&inputs, &outputs).map_err(CliError::Input)?;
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
    // The joined JSON, JUnit and HTML reports land together or not at all.
    let written = |e: WriteError| CliError::Input(e.to_string());
    let mut staged = Staged::new();
    let text = serde_json::to_string_pretty(&r)
        .map_err(|e| CliError::Input(format!("cannot encode JSON: {e}")))?;
    staged
        .stage_bytes(&a.output, text.as_bytes())
        .map_err(written)?;
    if let Some(p) = &a.junit {
        let xml = snell_check::junit::to_xml(
            "snell validate --calibrate",
            &r.provenance,
            &c.junit_cases(),
        );
        staged.stage_bytes(p, xml.as_bytes()).map_err(written)?;
    }
    if let Some(p) = &a.html {
        staged
            .stage_bytes(p, calibration_html(&r).as_bytes())
            .map_err(written)?;
    }
    staged.commit().map_err(written)?;
    Ok(())
}

/// Whether a part is a `fixtures check --json` report (it has `rows`), not a calibration's.
fn is_fixtures_report(p: &std::path::Path) -> bool {
    std::fs::read(p)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .is_some_and(|v| v.get("rows").is_some())
}
