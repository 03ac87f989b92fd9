//! `snell merge PART.json… -o ALL.json [--junit FILE] [--html FILE]`: join the shards of a
//! calibration (`validate --calibrate --shard I/N --json PART.json`), of a fixtures check
//! (`fixtures check --shard I/N --json PART.json`) or of a conformance run or check
//! (`conformance run|check --shard I/N --json PART.json`) into exactly what one unsharded run
//! reports. A missing, duplicated or foreign part, or parts of different commands, are an
//! error naming the part (exit 2).

use super::{CliError, provenance};
use clap::Args;
use snell_check::merge::{calibration_html, merge};
use snell_core::output::{Staged, WriteError, refuse_overwrite};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts: every shard's `--json` file (all calibrations, all fixtures checks or all
    /// conformance reports), each shard once, in any order.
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
    match kind_of_all(&a.parts)? {
        Kind::Fixtures => {
            if a.html.is_some() {
                return Err(CliError::Input(
                    "--html: a fixtures check has no HTML report (use --junit)".into(),
                ));
            }
            let r = snell_check::fixtures::check::merge(&a.parts, provenance())?;
            snell_check::fixtures::check::finish_merged(&r, &a.output, a.junit.as_deref())
        }
        Kind::Conformance => {
            let r = snell_check::conformance::part::merge(&a.parts, provenance())?;
            let out = super::conformance::ReportArgs {
                json: Some(a.output),
                html: a.html,
                junit: a.junit,
            };
            super::conformance::finish(&r, &out)
        }
        Kind::Calibration | Kind::Unknown => calibration(a),
    }
}

/// Merge calibration parts: print the table, write the reports.
fn calibration(a: MergeArgs) -> Result<(), CliError> {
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

/// The kind of report a part is, by its top-level fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `fixtures check --json` (it has `rows`).
    Fixtures,
    /// `conformance run|check --json` (it has `conformance`).
    Conformance,
    /// `validate --calibrate --json` (it has `runs`).
    Calibration,
    /// None of these (or unreadable): its merge names the part and what it is not.
    Unknown,
}

impl Kind {
    fn of(p: &std::path::Path) -> Kind {
        let v = std::fs::read(p)
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok());
        let has = |k: &str| v.as_ref().is_some_and(|v| v.get(k).is_some());
        if has("rows") {
            Kind::Fixtures
        } else if has("conformance") {
            Kind::Conformance
        } else if has("runs") {
            Kind::Calibration
        } else {
            Kind::Unknown
        }
    }

    fn name(self) -> &'static str {
        match self {
            Kind::Fixtures => "a fixtures check report",
            Kind::Conformance => "a conformance report",
            Kind::Calibration => "a calibration report",
            Kind::Unknown => "no report snell merges",
        }
    }
}

/// The one kind of every part (taken from the first it recognises), or an error naming the
/// first part of another kind: parts of different commands do not merge.
fn kind_of_all(parts: &[PathBuf]) -> Result<Kind, CliError> {
    let kinds: Vec<Kind> = parts.iter().map(|p| Kind::of(p)).collect();
    let Some(&first) = kinds.iter().find(|k| **k != Kind::Unknown) else {
        return Ok(Kind::Unknown);
    };
    let at = kinds.iter().position(|k| *k == first).expect("found");
    for (p, k) in parts.iter().zip(&kinds) {
        if *k != first && *k != Kind::Unknown {
            return Err(CliError::Input(format!(
                "{}: {}, but {} is {}: parts of different commands do not merge",
                p.display(),
                k.name(),
                parts[at].display(),
                first.name()
            )));
        }
    }
    Ok(first)
}
