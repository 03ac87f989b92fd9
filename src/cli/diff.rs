//! `snell diff REF TEST [--fail X ...] [--map OUT.png] [--json FILE]`.
//!
//! Exit status: 0 pass (warnings printed), 1 fail, 2 bad input (unreadable file, size or
//! channel mismatch, bad option).

use super::CliError;
use clap::Args;
use snell_check::diff::{
    DiffImage, DiffOptions, DiffReport, FlipMode, Thresholds, Verdict, VerdictMode, diff,
    flip::stage_error_map,
};
use snell_core::output::{Staged, refuse_overwrite};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct DiffArgs {
    /// Reference image (.exr with optional variance channels, or .png).
    pub reference: PathBuf,
    /// Test image (.exr or .png).
    pub test: PathBuf,
    /// idiff: a value fails if its absolute difference exceeds this (and the relative one
    /// exceeds --failrelative). Default 1e-6.
    #[arg(long)]
    pub fail: Option<f64>,
    /// idiff: relative failure threshold, against the mean of |REF| and |TEST|. Default 0.
    #[arg(long)]
    pub failrelative: Option<f64>,
    /// idiff: the image fails if more than this percentage of pixels fail. Default 0.
    #[arg(long)]
    pub failpercent: Option<f64>,
    /// idiff: the image fails if any value differs by more than this. Default infinite.
    #[arg(long)]
    pub hardfail: Option<f64>,
    /// idiff: this many failing pixels are allowed whatever the percentage. Default 0.
    #[arg(long)]
    pub allowfailures: Option<u64>,
    /// idiff: warning threshold (absolute). Default 1e-6.
    #[arg(long)]
    pub warn: Option<f64>,
    /// idiff: relative warning threshold. Default 0.
    #[arg(long)]
    pub warnrelative: Option<f64>,
    /// idiff: warn if more than this percentage of pixels warn. Default 0.
    #[arg(long)]
    pub warnpercent: Option<f64>,
    /// idiff: warn if any value differs by more than this. Default infinite.
    #[arg(long)]
    pub hardwarn: Option<f64>,
    /// Which checks decide.
    #[arg(long, value_enum, default_value_t = VerdictArg::Auto)]
    pub verdict: VerdictArg,
    /// Which FLIP to compute.
    #[arg(long, value_enum, default_value_t = FlipArg::Auto)]
    pub flip: FlipArg,
    /// Pin the HDR-FLIP exposure range, in stops: START:STOP.
    #[arg(long, value_parser = parse_exposure, allow_hyphen_values = true)]
    pub exposure: Option<(f64, f64)>,
    /// Fail if the FLIP mean exceeds this.
    #[arg(long)]
    pub flip_fail: Option<f64>,
    /// Write the FLIP error map (magma colour map) to this PNG.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Write every figure to this JSON file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a JUnit XML report (one testcase: TEST against REF) for CI systems.
    #[arg(long)]
    pub junit: Option<PathBuf>,
}

/// `START:STOP` in stops.
pub fn parse_exposure(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("\"{s}\": expected START:STOP, e.g. -3.5:2"))?;
    let p = |x: &str| {
        x.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("\"{x}\" is not a finite number"))
    };
    let (a, b) = (p(a)?, p(b)?);
    if a > b {
        return Err(format!("START {a} is above STOP {b}"));
    }
    Ok((a, b))
}

fn non_negative(name: &str, v: Option<f64>) -> Result<(), CliError> {
    match v {
        Some(x) if x.is_nan() || x < 0.0 => Err(CliError::Input(format!(
            "--{name} must be a non-negative number, got {x}"
        ))),
        _ => Ok(()),
    }
}

impl DiffArgs {
    /// The options this command line asks for.
    pub fn options(&self) -> Result<DiffOptions, CliError> {
        let d = Thresholds::default();
        for (n, v) in [
            ("fail", self.fail),
            ("failrelative", self.failrelative),
            ("failpercent", self.failpercent),
            ("hardfail", self.hardfail),
            ("warn", self.warn),
            ("warnrelative", self.warnrelative),
            ("warnpercent", self.warnpercent),
            ("hardwarn", self.hardwarn),
            ("flip-fail", self.flip_fail),
        ] {
            non_negative(n, v)?;
        }
        let thresholds = Thresholds {
            fail: self.fail.unwrap_or(d.fail),
            fail_relative: self.failrelative.unwrap_or(d.fail_relative),
            fail_percent: self.failpercent.unwrap_or(d.fail_percent),
            hard_fail: self.hardfail.unwrap_or(d.hard_fail),
            allow_failures: self.allowfailures.unwrap_or(d.allow_failures),
            warn: self.warn.unwrap_or(d.warn),
            warn_relative: self.warnrelative.unwrap_or(d.warn_relative),
            warn_percent: self.warnpercent.unwrap_or(d.warn_percent),
            hard_warn: self.hardwarn.unwrap_or(d.hard_warn),
        };
        let classic_explicit = self.fail.is_some()
            || self.failrelative.is_some()
            || self.failpercent.is_some()
            || self.hardfail.is_some()
            || self.allowfailures.is_some()
            || self.warn.is_some()
            || self.warnrelative.is_some()
            || self.warnpercent.is_some()
            || self.hardwarn.is_some();
        Ok(DiffOptions {
            thresholds,
            classic_explicit,
            verdict: self.verdict.into(),
            flip: self.flip.into(),
            exposure: self.exposure,
            flip_fail: self.flip_fail,
        })
    }
}

/// Stage a serialisable value as pretty JSON.
fn stage_json(
    staged: &mut Staged,
    path: &Path,
    value: &impl serde::Serialize,
) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::Input(format!("cannot encode JSON: {e}")))?;
    staged
        .stage_bytes(path, text.as_bytes())
        .map_err(|e| CliError::Input(e.to_string()))
}

#[derive(serde::Serialize)]
struct JsonOut<'a> {
    reference: String,
    test: String,
    #[serde(flatten)]
    report: &'a DiffReport,
    /// The same block the validate report has: which snell, command line, threads, host.
    provenance: snell_check::provenance::Provenance,
}

pub fn run(a: DiffArgs) -> Result<(), CliError> {
    let opts = a.options()?;
    if a.map.is_some() && opts.flip == FlipMode::Off {
        return Err(CliError::Input("--map needs FLIP (not --flip off)".into()));
    }
    if opts.flip == FlipMode::Off && a.flip_fail.is_some() {
        return Err(CliError::Input(
            "--flip-fail needs FLIP (not --flip off)".into(),
        ));
    }
    let outputs: Vec<(&str, &Path)> = [
        ("--map", &a.map),
        ("--json", &a.json),
        ("--junit", &a.junit),
    ]
    .into_iter()
    .filter_map(|(t, p)| p.as_deref().map(|p| (t, p)))
    .collect();
    refuse_overwrite(&[("REF", &a.reference), ("TEST", &a.test)], &outputs)
        .map_err(CliError::Input)?;
    let input = |e: snell_check::diff::DiffError| CliError::Input(e.to_string());
    let reference = DiffImage::load(&a.reference).map_err(input)?;
    if matches!(opts.verdict, VerdictMode::Stats | VerdictMode::Both)
        && reference.variance.is_none()
    {
        return Err(CliError::Input(format!(
            "{}: --verdict {} needs REF's variance channels (variance.R/G/B); it has none",
            a.reference.display(),
            if opts.verdict == VerdictMode::Stats {
                "stats"
            } else {
                "both"
            }
        )));
    }
    let test = DiffImage::load(&a.test).map_err(input)?;
    let outcome = diff(&reference, &test, &opts).map_err(input)?;
    let report = &outcome.report;
    // The map and the JSON land together or not at all.
    let mut staged = Staged::new();
    if let (Some(path), Some(map)) = (&a.map, &outcome.flip_map) {
        stage_error_map(&mut staged, path, report.width, report.height, map).map_err(input)?;
    }
    if let Some(path) = &a.json {
        let out = JsonOut {
            reference: a.reference.display().to_string(),
            test: a.test.display().to_string(),
            report,
            provenance: super::provenance(),
        };
        stage_json(&mut staged, path, &out)?;
    }
    if let Some(path) = &a.junit {
        let name = a.test.display().to_string();
        let mut t = snell_check::junit::TestCase::new(&name, "diff", 0.0);
        if report.verdict == Verdict::Fail {
            t.failure = Some(report.summary_line());
        }
        let prov = super::provenance();
        let xml = snell_check::junit::to_xml("snell diff", &prov, &[t]);
        staged
            .stage_bytes(path, xml.as_bytes())
            .map_err(|e| CliError::Input(e.to_string()))?;
    }
    staged
        .commit()
        .map_err(|e| CliError::Input(e.to_string()))?;
    for n in &report.notes {
        eprintln!("snell: note: {n}");
    }
    println!("{}", report.summary_line());
    match report.verdict {
        Verdict::Fail => Err(CliError::Failed(format!(
            "diff failed: {}",
            report.reasons.join("; ")
        ))),
        Verdict::Warn => {
            eprintln!("snell: warning: {}", report.reasons.join("; "));
            Ok(())
        }
        Verdict::Pass => Ok(()),
    }
}

/// `--verdict`: which checks decide (`snell_check::diff::VerdictMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum VerdictArg {
    /// Statistics if REF has variance channels and no idiff threshold was given; the classic
    /// thresholds if REF has no variance; both if it has variance and a threshold was given.
    Auto,
    Stats,
    Classic,
    Both,
}

impl From<VerdictArg> for VerdictMode {
    fn from(v: VerdictArg) -> Self {
        match v {
            VerdictArg::Auto => VerdictMode::Auto,
            VerdictArg::Stats => VerdictMode::Stats,
            VerdictArg::Classic => VerdictMode::Classic,
            VerdictArg::Both => VerdictMode::Both,
        }
    }
}

/// `--flip`: which FLIP to compute (`snell_check::diff::FlipMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FlipArg {
    /// LDR-FLIP if both inputs are 8-bit PNGs, HDR-FLIP otherwise.
    Auto,
    Ldr,
    Hdr,
    Off,
}

impl From<FlipArg> for FlipMode {
    fn from(v: FlipArg) -> Self {
        match v {
            FlipArg::Auto => FlipMode::Auto,
            FlipArg::Ldr => FlipMode::Ldr,
            FlipArg::Hdr => FlipMode::Hdr,
            FlipArg::Off => FlipMode::Off,
        }
    }
}
