//! `snell conformance export|check|run`: the oracle suite judging any renderer
//! (docs/conformance.md).

use super::{CliError, progress_bar, provenance};
use clap::{Args, Subcommand};
use snell_check::conformance::check::check;
use snell_check::conformance::export::{ExportOptions, export};
use snell_check::conformance::run::{Renderer, parse_renderer, render_all};
use snell_check::conformance::translate_mitsuba::Mistranslation;
use snell_check::conformance::{Format, Manifest};
use snell_check::shard::Shard;
use snell_check::validate::Profile;
use snell_check::validate::Report;
use snell_check::validate::html::page;
use snell_core::mutant::Mutant;
use snell_core::output::{Staged, WriteError, refuse_overwrite};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ConformanceArgs {
    #[command(subcommand)]
    pub command: Sub,
}

#[derive(Debug, Subcommand)]
pub enum Sub {
    /// Write the cases posed as images: scenes per replicate, expected images, manifest.json.
    Export {
        /// Output directory (created; must be empty or a previous export).
        dir: PathBuf,
        /// Scene format: snell (JSON) or mitsuba (Mitsuba 3 XML).
        #[arg(long, default_value = "snell", value_parser = parse_format)]
        format: Format,
        /// quick (CI) or full (more samples and replicates).
        #[arg(long, default_value = "quick", value_parser = parse_profile)]
        profile: Profile,
        /// Suite seed: the same seed poses the scenes `snell validate --seed` renders.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Power checks only (mitsuba): deliberately mistranslate (gaussian, dimmer, ior, flipped, diameter).
        #[arg(long, value_parser = parse_wrong)]
        mistranslate: Option<Mistranslation>,
        #[arg(short, long)]
        quiet: bool,
    },
    /// Judge a renderer's EXRs (named in the manifest) against the exact expected images.
    Check {
        dir: PathBuf,
        /// Directory holding the renders.
        #[arg(long)]
        renders: PathBuf,
        /// Only shard I of N of the cases (every N-th, in manifest order), each at its α in
        /// the whole export; join the parts' --json files with `snell merge`.
        #[arg(long, value_parser = Shard::parse)]
        shard: Option<Shard>,
        #[command(flatten)]
        out: ReportArgs,
    },
    /// Render every scene of an export, then check (exit 0 pass, 1 fail, 2 bad input).
    Run {
        dir: PathBuf,
        /// snell, mitsuba[:VARIANT] (default scalar_rgb), or a shell command template with
        /// {scene} {out} {spp} {seed}.
        #[arg(long)]
        renderer: String,
        /// Where the renders go (default DIR/renders).
        #[arg(long)]
        renders: Option<PathBuf>,
        /// Renderer snell only: inject a bug of the mutant catalogue (`snell validate --mutant list`).
        #[arg(long)]
        mutant: Option<String>,
        /// Python with Mitsuba 3 installed (renderer mitsuba).
        #[arg(long, default_value = "python3")]
        python: String,
        /// The Mitsuba renderer script.
        #[arg(long, default_value = "tools/mitsuba_conformance.py")]
        mitsuba_script: String,
        /// Only render and check shard I of N of the cases (every N-th, in manifest order),
        /// each at its α in the whole export; join the parts' --json files with `snell merge`.
        #[arg(long, value_parser = Shard::parse)]
        shard: Option<Shard>,
        #[arg(short, long)]
        quiet: bool,
        #[command(flatten)]
        out: ReportArgs,
    },
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Write the JSON report (`snell validate`'s schema).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the HTML page.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Write a JUnit XML report (one testcase per case) for CI systems.
    #[arg(long)]
    pub junit: Option<PathBuf>,
}

fn parse_format(s: &str) -> Result<Format, String> {
    Format::parse(s).ok_or_else(|| format!("unknown format {s:?} (expected snell or mitsuba)"))
}

fn parse_profile(s: &str) -> Result<Profile, String> {
    Profile::parse(s).ok_or_else(|| format!("unknown profile {s:?} (expected quick or full)"))
}

fn parse_wrong(s: &str) -> Result<Mistranslation, String> {
    Mistranslation::parse(s).ok_or_else(|| {
        format!(
            "unknown mistranslation {s:?} (expected gaussian, dimmer, ior, flipped or diameter)"
        )
    })
}

pub fn run(a: ConformanceArgs) -> Result<(), CliError> {
    match a.command {
        Sub::Export {
            dir,
            format,
            profile,
            seed,
            mistranslate,
            quiet,
        } => {
            let opts = ExportOptions {
                format,
                profile,
                seed,
                mistranslate,
            };
            let pb = progress_bar(0, quiet, "export");
            let m = export(&dir, &opts, &|i, n, id| {
                pb.set_length(n as u64);
                pb.set_position(i as u64);
                pb.set_message(id.to_string());
            })?;
            pb.finish_and_clear();
            summary(&dir, &m);
            Ok(())
        }
        Sub::Check {
            dir,
            renders,
            shard,
            out,
        } => judge(&dir, &renders, &out, shard, None, None),
        Sub::Run {
            dir,
            renderer,
            renders,
            mutant,
            python,
            mitsuba_script,
            shard,
            quiet,
            out,
        } => {
            let mut r =
                parse_renderer(&renderer, &python, &mitsuba_script).map_err(CliError::Input)?;
            if let Some(name) = &mutant {
                let m = Mutant::parse(name)
                    .ok_or_else(|| CliError::Input(format!("unknown mutant {name:?}")))?;
                match &mut r {
                    Renderer::Snell { mutant } => *mutant = Some(m),
                    _ => return Err(CliError::Input("--mutant needs --renderer snell".into())),
                }
            }
            let renders = renders.unwrap_or_else(|| dir.join("renders"));
            render_all(&dir, &renders, &r, shard, quiet)?;
            let name = Some(r.name());
            judge(&dir, &renders, &out, shard, name, mutant)
        }
    }
}

fn summary(dir: &Path, m: &Manifest) {
    let reps: usize = m.cases.iter().map(|c| c.replicates.len()).sum();
    println!(
        "exported {} cases ({reps} scenes, {:?}, profile {}, seed {}) to {}; {} cases not exported:",
        m.cases.len(),
        m.format,
        m.profile,
        m.seed,
        dir.display(),
        m.unsupported.len()
    );
    for u in &m.unsupported {
        println!("  {:<44} {}", u.id, u.reason);
    }
}

/// Check the renders (of `shard`'s cases), then print and write the report. `renderer` and
/// `mutant` are what rendered them, when this process did.
fn judge(
    dir: &Path,
    renders: &Path,
    out: &ReportArgs,
    shard: Option<Shard>,
    renderer: Option<String>,
    mutant: Option<String>,
) -> Result<(), CliError> {
    let outputs: Vec<(&str, &Path)> = [
        ("--json", &out.json),
        ("--html", &out.html),
        ("--junit", &out.junit),
    ]
    .into_iter()
    .filter_map(|(t, p)| p.as_deref().map(|p| (t, p)))
    .collect();
    refuse_overwrite(&[("manifest", &dir.join("manifest.json"))], &outputs)
        .map_err(CliError::Input)?;
    let mut report = check(dir, renders, shard, renderer)?;
    // The export's profile and seed, and this binary's version, commit and command line.
    report.provenance = snell_check::provenance::Provenance {
        profile: report.provenance.profile.take(),
        seed: report.provenance.seed,
        shard: report.provenance.shard.take(),
        mutant,
        ..provenance()
    };
    if let Some(s) = shard {
        eprintln!(
            "shard {s}: {} of the export's tests; join the parts' --json files with `snell merge`",
            report.summary.total
        );
    }
    finish(&report, out)
}

/// Print a (possibly merged) conformance report's table, write its JSON, HTML and JUnit
/// reports (together or not at all), and exit as its verdicts say.
pub(crate) fn finish(report: &Report, out: &ReportArgs) -> Result<(), CliError> {
    print!("{}", report.table());
    // The JSON report, the HTML page and the JUnit report land together or not at all.
    let written = |e: WriteError| CliError::Input(e.to_string());
    let mut staged = Staged::new();
    if let Some(p) = &out.json {
        staged
            .stage_bytes(p, report.to_json().as_bytes())
            .map_err(written)?;
    }
    if let Some(p) = &out.html {
        staged
            .stage_bytes(p, page(report).as_bytes())
            .map_err(written)?;
    }
    if let Some(p) = &out.junit {
        let xml = snell_check::junit::to_xml(
            "snell conformance check",
            &report.provenance,
            &report.junit_cases(),
        );
        staged.stage_bytes(p, xml.as_bytes()).map_err(written)?;
    }
    staged.commit().map_err(written)?;
    if report.all_passed() {
        Ok(())
    } else {
        Err(CliError::Failed(format!(
            "conformance failed: {} of {} cases",
            report.summary.failed, report.summary.total
        )))
    }
}
