//! `snell validate [--profile quick|full] [--seed N] [--only PATTERN] [--json FILE]
//! [--html FILE] [--quiet]`, and `--calibrate --seeds K`.

use super::{CliError, progress_bar};
use crate::validate::calibrate::calibrate;
use crate::validate::html::write_html;
use crate::validate::suite::{Options, Profile, run, select};
use clap::Args;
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
    /// Write the report as JSON (DESIGN.md "Validation report").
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
    if report.all_passed() {
        Ok(())
    } else {
        Err(CliError::Failed(format!(
            "validation failed: {} of {} cases",
            report.summary.failed, report.summary.total
        )))
    }
}
