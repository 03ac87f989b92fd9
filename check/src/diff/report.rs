//! The diff report: every figure (serialised by `--json`), which checks decided, the verdict
//! with its reasons, and the one-line summary printed on stdout.

use super::{
    ClassicReport, DiffImage, DiffOptions, FlipReport, SourceKind, StatsReport, Verdict,
    VerdictMode, count_non_finite,
};
use serde::Serialize;

/// Everything a diff found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiffReport {
    pub(crate) snell_version: &'static str,
    pub width: usize,
    pub height: usize,
    pub(crate) channels: Vec<String>,
    pub(crate) reference_kind: SourceKind,
    pub(crate) test_kind: SourceKind,
    pub(crate) reference_variance: bool,
    pub(crate) test_variance: bool,
    pub(crate) ignored_channels_reference: Vec<String>,
    pub(crate) ignored_channels_test: Vec<String>,
    /// NaN or Inf values in TEST (any is a failure).
    pub non_finite_test: u64,
    pub classic: ClassicReport,
    pub stats: Option<StatsReport>,
    pub flip: Option<FlipReport>,
    pub(crate) verdict_mode: VerdictMode,
    /// The checks that decided: "stats", "classic", "flip".
    pub deciding: Vec<&'static str>,
    pub verdict: Verdict,
    /// Why it failed or warned.
    pub reasons: Vec<String>,
    /// Caveats about the comparison itself.
    pub notes: Vec<String>,
}

/// Decide the verdict from the figures and the options.
pub(crate) fn assemble(
    reference: &DiffImage,
    test: &DiffImage,
    opts: &DiffOptions,
    classic: ClassicReport,
    stats: Option<StatsReport>,
    flip: Option<FlipReport>,
) -> DiffReport {
    let mut notes = Vec::new();
    let mut reasons = Vec::new();
    let mut deciding = Vec::new();
    let (use_stats, use_classic) = match opts.verdict {
        VerdictMode::Auto => match stats {
            Some(_) => (true, opts.classic_explicit),
            None => (false, true),
        },
        VerdictMode::Stats => (true, false),
        VerdictMode::Classic => (false, true),
        VerdictMode::Both => (true, true),
    };
    let mut verdict = Verdict::Pass;
    let non_finite_test = count_non_finite(test);
    if non_finite_test > 0 {
        verdict = Verdict::Fail;
        reasons.push(format!("TEST has {non_finite_test} NaN or infinite values"));
    }
    if use_stats {
        deciding.push("stats");
        match &stats {
            None => {
                verdict = Verdict::Fail;
                reasons
                    .push("statistical verdict asked for, but REF has no variance channels".into());
            }
            Some(s) => {
                if !s.pass_pooled {
                    reasons.push(format!(
                        "pooled bias: z = {:.2} (R {:.2}, G {:.2}, B {:.2}) beyond ±{:.2}; relative bias {:+.3}%",
                        s.pooled_z,
                        s.pooled_z_rgb[0],
                        s.pooled_z_rgb[1],
                        s.pooled_z_rgb[2],
                        s.pooled_critical,
                        100.0 * s.relative_bias
                    ));
                }
                if !s.pass_max_z {
                    let t = s.max_z_dof.map_or(String::new(), |nu| {
                        format!(
                            " (normal equivalent of t = {:.2} on {nu:.1} dof)",
                            s.max_z_raw
                        )
                    });
                    reasons.push(format!(
                        "local difference: max |z| = {:.2}{t} at ({}, {}, {}) beyond {:.2}",
                        s.max_abs_z, s.max_z_at.0, s.max_z_at.1, s.max_z_at.2, s.max_z_critical
                    ));
                }
                if s.zero_variance_mismatched > 0 {
                    reasons.push(format!(
                        "{} zero-variance values differ",
                        s.zero_variance_mismatched
                    ));
                }
                if !s.pass {
                    verdict = Verdict::Fail;
                }
                if !s.test_variance_used {
                    notes.push("TEST has no variance channels: treated as exact".into());
                }
            }
        }
    }
    if use_classic {
        deciding.push("classic");
        let c = &classic;
        if c.verdict > Verdict::Pass {
            reasons.push(format!(
                "idiff: {} pixels ({:.3}%) over fail {}, {} ({:.3}%) over warn {}, max {} at ({}, {}, {})",
                c.pixels_failed,
                c.percent_failed,
                c.thresholds.fail,
                c.pixels_warned,
                c.percent_warned,
                c.thresholds.warn,
                crate::validate::report::num(c.max_abs),
                c.max_at.0,
                c.max_at.1,
                c.max_at.2
            ));
        }
        verdict = verdict.max(c.verdict);
    }
    if let (Some(limit), Some(f)) = (opts.flip_fail, &flip) {
        deciding.push("flip");
        if f.mean > limit {
            verdict = Verdict::Fail;
            reasons.push(format!("FLIP mean {:.4} above {limit}", f.mean));
        }
    }
    for (who, img) in [("REF", reference), ("TEST", test)] {
        if !img.ignored_channels.is_empty() {
            notes.push(format!(
                "{who}: ignored channels [{}]",
                img.ignored_channels.join(", ")
            ));
        }
    }
    DiffReport {
        snell_version: env!("CARGO_PKG_VERSION"),
        width: reference.width,
        height: reference.height,
        channels: reference.layout.clone(),
        reference_kind: reference.kind,
        test_kind: test.kind,
        reference_variance: reference.variance.is_some(),
        test_variance: test.variance.is_some(),
        ignored_channels_reference: reference.ignored_channels.clone(),
        ignored_channels_test: test.ignored_channels.clone(),
        non_finite_test,
        classic,
        stats,
        flip,
        verdict_mode: opts.verdict,
        deciding,
        verdict,
        reasons,
        notes,
    }
}

impl DiffReport {
    /// One line: verdict, deciding checks, headline figures, first reason.
    pub fn summary_line(&self) -> String {
        let mut parts = vec![format!(
            "{} [{}]",
            self.verdict.name(),
            self.deciding.join("+")
        )];
        if let Some(s) = &self.stats {
            parts.push(format!(
                "pooled z {:+.2} (p {:.2e}), max|z| {:.2}/{:.2}",
                s.pooled_z, s.pooled_p, s.max_abs_z, s.max_z_critical
            ));
        }
        if let Some(f) = &self.flip {
            parts.push(format!(
                "{}-FLIP mean {:.4} p95 {:.4}",
                f.mode, f.mean, f.p95
            ));
        }
        let c = &self.classic;
        // idiff's failing-pixel count is a verdict only where the classic thresholds decide;
        // inside a statistical PASS it would read as a contradiction.
        if self.deciding.contains(&"classic") {
            parts.push(format!(
                "RMSE {:.3e}, max {:.3e}, fail {:.2}%",
                c.rmse, c.max_abs, c.percent_failed
            ));
        } else {
            parts.push(format!("RMSE {:.3e}, max {:.3e}", c.rmse, c.max_abs));
        }
        if self.non_finite_test > 0 {
            parts.push(format!("{} NaN/Inf in TEST", self.non_finite_test));
        }
        if let Some(r) = self.reasons.first() {
            parts.push(r.clone());
        }
        parts.join("; ")
    }
}
