//! `snell validate [--profile quick|full] [--seed N] [--only PATTERN] [--budget profile|selected]
//! [--threads N] [--json FILE] [--html FILE] [--junit FILE] [--quiet]`, `--list`,
//! `--calibrate --seeds K [--shard I/N]`, and the mutant catalogue: `--mutant NAME` (the suite
//! with one bug injected) and `--mutants` (every mutant in turn).

use super::{CliError, progress_bar, provenance};
use clap::Args;
use snell_check::shard::Shard;
use snell_check::validate::budget::FAMILY_ALPHA;
use snell_check::validate::calibrate::{CalibrationReport, calibrate_runs};
use snell_check::validate::html::page;
use snell_check::validate::mutants::{run_catalogue, table};
use snell_check::validate::suite::{Budget, Kind, Options, Profile, run};
use snell_core::output::{Staged, WriteError, refuse_overwrite};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// quick (default; CI, under 60 s) or full (more samples and cases, under 15 min).
    #[arg(long, default_value = "quick", value_parser = parse_profile)]
    pub profile: Profile,
    /// Suite seed: every case derives its own seed from it.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run only the cases whose id matches: a glob (`*`, `?`, `[…]`, `{a,b}`) or else a
    /// substring. A case keeps its α (and so its verdict) of the whole suite.
    #[arg(long)]
    pub only: Option<String>,
    /// Share the family α over the whole profile (default: `--only` changes no verdict) or over
    /// the `selected` cases only.
    #[arg(long, default_value = "profile", value_parser = parse_budget)]
    pub budget: Budget,
    /// Print the cases (id, area, test kind, α share) of the profile and `--only`, and exit.
    #[arg(long)]
    pub list: bool,
    /// Worker threads, 1..=1024 (default: all cores). Results are identical for every count.
    #[arg(long, value_parser = super::threads_parser())]
    pub threads: Option<usize>,
    /// Write the report as JSON (docs/report-schema.md).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a self-contained HTML page (table, convergence plots, image panels).
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Write a JUnit XML report (one testcase per case) for CI systems.
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// Calibrate the false-alarm rate over `--seeds K` seeds instead of one run.
    #[arg(long)]
    pub calibrate: bool,
    /// Number of seeds for `--calibrate`.
    #[arg(long, default_value_t = 50, requires = "calibrate")]
    pub seeds: u64,
    /// With `--calibrate`: run only shard I of N (every N-th seed); join the parts' `--json`
    /// files with `snell merge`.
    #[arg(long, value_parser = Shard::parse, requires = "calibrate")]
    pub shard: Option<Shard>,
    /// Inject one bug of the mutant catalogue (`--mutant list` names them) and run the suite:
    /// it must fail (exit 1).
    #[arg(long, conflicts_with_all = ["mutants", "calibrate"])]
    pub mutant: Option<String>,
    /// Run the unmodified suite, then the suite under every mutant in turn; print mutant,
    /// catching case and p-value. Exit 0 only if the unmodified tracer passes and every mutant
    /// is caught.
    #[arg(long, conflicts_with = "calibrate")]
    pub mutants: bool,
}

fn parse_profile(s: &str) -> Result<Profile, String> {
    Profile::parse(s).ok_or_else(|| format!("unknown profile {s:?} (quick or full)"))
}

fn parse_budget(s: &str) -> Result<Budget, String> {
    Budget::parse(s).ok_or_else(|| format!("unknown budget {s:?} (profile or selected)"))
}

pub fn run_cmd(args: ValidateArgs) -> Result<(), CliError> {
    let outputs: Vec<(&str, &std::path::Path)> = [
        ("--json", &args.json),
        ("--html", &args.html),
        ("--junit", &args.junit),
    ]
    .into_iter()
    .filter_map(|(t, p)| p.as_deref().map(|p| (t, p)))
    .collect();
    refuse_overwrite(&[], &outputs).map_err(CliError::Input)?;
    if args.calibrate && args.seeds == 0 {
        return Err(CliError::Input(
            "--seeds must be at least 1 (the false-alarm rate of 0 runs is undefined)".into(),
        ));
    }
    if args.calibrate && args.shard.is_some() && args.html.is_some() {
        return Err(CliError::Input(
            "--html: a shard has no calibration to draw; give --html to `snell merge`".into(),
        ));
    }
    let pool = snell_check::fixtures::pool(args.threads)?;
    pool.install(|| run_in_pool(args))
}

fn run_in_pool(args: ValidateArgs) -> Result<(), CliError> {
    let opts = Options {
        profile: args.profile,
        seed: args.seed,
        only: args.only.clone(),
        budget: args.budget,
    };
    let defs = opts.cases().map_err(CliError::Input)?;
    let n = defs.len();
    if n == 0 {
        return Err(CliError::Input(format!(
            "--only {:?} matches no case",
            args.only.unwrap_or_default()
        )));
    }
    if args.list {
        let alpha = opts.case_alpha().map_err(CliError::Input)?;
        for d in &defs {
            let (kind, a) = match d.kind {
                Kind::Null => ("null", format!("{alpha:.3e}")),
                Kind::Power => ("power", format!("{alpha:.3e}")),
                Kind::Deterministic => ("deterministic", "-".to_string()),
            };
            println!("{:<44} {:<16} {:<13} α {a}", d.id, d.area(), kind);
        }
        println!(
            "{n} case(s); family α = {FAMILY_ALPHA} shared over the {}",
            if args.budget == Budget::Selected {
                "selected cases"
            } else {
                "whole profile"
            }
        );
        return Ok(());
    }
    if args.mutant.as_deref() == Some("list") {
        for m in snell_core::mutant::ALL {
            println!("{}", m.name());
        }
        return Ok(());
    }
    let mutant = match args.mutant.as_deref() {
        None => None,
        Some(name) => Some(snell_core::mutant::Mutant::parse(name).ok_or_else(|| {
            CliError::Input(format!(
                "--mutant {name:?}: unknown mutant (`--mutant list` names them)"
            ))
        })?),
    };
    if args.mutants {
        return run_catalogue_cmd(&opts, n, args.quiet);
    }
    let _selected = snell_core::mutant::scoped(mutant);
    if args.calibrate {
        return calibrate_cmd(&args, &opts);
    }
    let pb = progress_bar(n as u64, args.quiet, "validate");
    let mut report = run(&opts, &|i, id| {
        pb.set_position(i as u64);
        pb.set_message(id.to_string());
    })
    .map_err(CliError::Input)?;
    pb.finish_and_clear();
    report.provenance = Provenance {
        profile: report.provenance.profile.take(),
        seed: report.provenance.seed,
        only: report.provenance.only.take(),
        mutant: report.provenance.mutant.take(),
        ..provenance()
    };
    print!("{}", report.table());
    // The JSON report and the HTML page land together or not at all.
    let written = |e: WriteError| CliError::Input(e.to_string());
    let mut staged = Staged::new();
    if let Some(p) = &args.json {
        staged
            .stage_bytes(p, report.to_json().as_bytes())
            .map_err(written)?;
    }
    if let Some(p) = &args.html {
        staged
            .stage_bytes(p, page(&report).as_bytes())
            .map_err(written)?;
    }
    if let Some(p) = &args.junit {
        let xml =
            snell_check::junit::to_xml("snell validate", &report.provenance, &report.junit_cases());
        staged.stage_bytes(p, xml.as_bytes()).map_err(written)?;
    }
    staged.commit().map_err(written)?;
    if let Some(m) = mutant {
        return if report.all_passed() {
            Err(CliError::Failed(format!(
                "mutant {} was NOT caught: every case passed",
                m.name()
            )))
        } else {
            Err(CliError::Failed(format!(
                "mutant {} caught by {} of {} cases",
                m.name(),
                report.summary.failed,
                report.summary.total
            )))
        };
    }
    if report.all_passed() {
        Ok(())
    } else {
        Err(CliError::Failed(format!(
            "validation failed: {} of {} cases",
            report.summary.failed, report.summary.total
        )))
    }
}

use snell_check::provenance::Provenance;

/// `--calibrate [--shard I/N]`: the table (of the whole calibration; a shard prints what it
/// ran), `--json` for `snell merge`, `--junit`.
fn calibrate_cmd(args: &ValidateArgs, opts: &Options) -> Result<(), CliError> {
    let mine = (0..args.seeds)
        .filter(|k| args.shard.is_none_or(|s| s.includes(*k)))
        .count();
    let pb = progress_bar(mine as u64, args.quiet, "calibrate");
    let runs = calibrate_runs(opts, args.seeds, args.shard, &|s| pb.set_position(s))
        .map_err(CliError::Input)?;
    pb.finish_and_clear();
    let mut prov = provenance();
    prov.profile = Some(opts.profile.name().to_string());
    prov.seed = Some(opts.seed);
    prov.only = opts.only.clone();
    prov.shard = args.shard.map(|s| s.to_string());
    let findings = runs.findings();
    match args.shard {
        None => print!("{}", findings.table()),
        Some(s) => println!(
            "shard {s}: {} of {} seeds run; join the parts' --json files with `snell merge`",
            runs.runs.len(),
            args.seeds
        ),
    }
    // The JSON, JUnit and HTML reports land together or not at all.
    let written = |e: WriteError| CliError::Input(e.to_string());
    let mut staged = Staged::new();
    if let Some(p) = &args.junit {
        let xml = snell_check::junit::to_xml(
            "snell validate --calibrate",
            &prov,
            &findings.junit_cases(),
        );
        staged.stage_bytes(p, xml.as_bytes()).map_err(written)?;
    }
    let report = CalibrationReport {
        provenance: prov,
        calibration: args.shard.is_none().then_some(findings),
        runs,
    };
    if let Some(p) = &args.json {
        let text = serde_json::to_string_pretty(&report)
            .map_err(|e| CliError::Input(format!("cannot encode JSON: {e}")))?;
        staged.stage_bytes(p, text.as_bytes()).map_err(written)?;
    }
    if let Some(p) = &args.html {
        let page = snell_check::merge::calibration_html(&report);
        staged.stage_bytes(p, page.as_bytes()).map_err(written)?;
    }
    staged.commit().map_err(written)?;
    Ok(())
}

/// `--mutants`: the catalogue table on stdout.
fn run_catalogue_cmd(opts: &Options, n: usize, quiet: bool) -> Result<(), CliError> {
    let list = snell_core::mutant::ALL;
    let pb = progress_bar(((list.len() + 1) * n) as u64, quiet, "mutants");
    let rows = run_catalogue(&list, opts, &|r, i, id| {
        pb.set_position((r * n + i) as u64);
        pb.set_message(id.to_string());
    })
    .map_err(CliError::Input)?;
    pb.finish_and_clear();
    print!("{}", table(&rows));
    let bad: Vec<String> = rows
        .iter()
        .filter(|r| !r.ok())
        .map(|r| {
            r.mutant
                .map_or("the unmodified tracer failed".into(), |m| m.name().into())
        })
        .collect();
    if bad.is_empty() {
        Ok(())
    } else {
        Err(CliError::Failed(format!("not caught: {}", bad.join(", "))))
    }
}
