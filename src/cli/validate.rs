//! `snell validate [--profile quick|full] [--seed N] [--only PATTERN] [--json FILE]
//! [--html FILE] [--quiet]`, `--calibrate --seeds K`, and the mutant catalogue:
//! `--mutant NAME` (the suite with one bug injected) and `--mutants` (every mutant in turn).

use super::{CliError, progress_bar};
use clap::Args;
use snell_check::validate::calibrate::calibrate;
use snell_check::validate::html::write_html;
use snell_check::validate::mutants::{run_catalogue, table};
use snell_check::validate::suite::{Options, Profile, run, select};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// quick (default; CI, under 60 s) or full (more samples and cases, under 15 min).
    #[arg(long, default_value = "quick", value_parser = parse_profile)]
    pub profile: Profile,
    /// Suite seed: every case derives its own seed from it.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run only the cases whose id matches: a glob (`*`, `?`) or else a substring.
    #[arg(long)]
    pub only: Option<String>,
    /// Write the report as JSON (docs/report-schema.md).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a self-contained HTML page (table, convergence plots, image panels).
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// Calibrate the false-alarm rate over `--seeds K` seeds instead of one run.
    #[arg(long)]
    pub calibrate: bool,
    /// Number of seeds for `--calibrate`.
    #[arg(long, default_value_t = 50, requires = "calibrate")]
    pub seeds: u64,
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

pub fn run_cmd(args: ValidateArgs) -> Result<(), CliError> {
    let opts = Options {
        profile: args.profile,
        seed: args.seed,
        only: args.only.clone(),
    };
    let n = select(opts.profile, opts.only.as_deref()).len();
    if n == 0 {
        return Err(CliError::Input(format!(
            "--only {:?} matches no case",
            args.only.unwrap_or_default()
        )));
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
    snell_core::mutant::select(mutant);
    if args.calibrate {
        let pb = progress_bar(args.seeds, args.quiet, "calibrate");
        let c = calibrate(&opts, args.seeds, &|s| pb.set_position(s));
        pb.finish_and_clear();
        print!("{}", c.table());
        return Ok(());
    }
    let pb = progress_bar(n as u64, args.quiet, "validate");
    let report = run(&opts, &|i, id| {
        pb.set_position(i as u64);
        pb.set_message(id.to_string());
    });
    pb.finish_and_clear();
    print!("{}", report.table());
    let io = |what: &str, p: &PathBuf, e: std::io::Error| {
        CliError::Input(format!("cannot write {what} {}: {e}", p.display()))
    };
    if let Some(p) = &args.json {
        report.write_json(p).map_err(|e| io("JSON report", p, e))?;
    }
    if let Some(p) = &args.html {
        write_html(&report, p).map_err(|e| io("HTML page", p, e))?;
    }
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

/// `--mutants`: the catalogue table on stdout.
fn run_catalogue_cmd(opts: &Options, n: usize, quiet: bool) -> Result<(), CliError> {
    let list = snell_core::mutant::ALL;
    let pb = progress_bar(((list.len() + 1) * n) as u64, quiet, "mutants");
    let rows = run_catalogue(&list, opts, &|r, i, id| {
        pb.set_position((r * n + i) as u64);
        pb.set_message(id.to_string());
    });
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
