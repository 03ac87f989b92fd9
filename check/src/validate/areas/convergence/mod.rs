//! Convergence rates (FCG 13.4.1; Mitchell 1996, "Consequences of stratified sampling in
//! graphics"): on pixels crossed by a straight edge, the RMS error of random sampling falls as
//! `N^{-1/2}` and that of jittered sampling as `N^{-3/4}`. The log–log slope of RMSE against
//! spp is fitted by least squares; its t confidence interval at the case's level must contain
//! its own theory and exclude the other sampler's.
//!
//! `.edge.*` render chosen pixels of a 1024² view through the tracer; `.strips.*` pose the
//! same test as images (`strips.rs`): an spp ladder of full renders of a small view crossed by
//! straight edges, which `snell conformance export` hands to any renderer.

mod strips;

pub(crate) use strips::strips_pose;

use super::antialiasing::{edge_setup, render_list};
use crate::validate::case::{Case, Plot, Series, test};
use crate::validate::suite::{CaseDef, Ctx, Kind};

/// Theoretical slopes of log RMSE against log spp.
pub(crate) const SLOPE_RANDOM: f64 = -0.5;
pub(crate) const SLOPE_JITTERED: f64 = -0.75;

pub(crate) fn cases() -> Vec<CaseDef> {
    vec![
        CaseDef::new("convergence.edge.random", Kind::Null, |c| {
            slope(c, "random", SLOPE_RANDOM, SLOPE_JITTERED)
        }),
        CaseDef::new("convergence.edge.jittered", Kind::Null, |c| {
            slope(c, "jittered", SLOPE_JITTERED, SLOPE_RANDOM)
        }),
        CaseDef::new("convergence.strips.random", Kind::Null, |c| {
            strips::ladder(c, "random", SLOPE_RANDOM, SLOPE_JITTERED)
        }),
        CaseDef::new("convergence.strips.jittered", Kind::Null, |c| {
            strips::ladder(c, "jittered", SLOPE_JITTERED, SLOPE_RANDOM)
        }),
    ]
}

/// Square sample counts of the sweep (stratified samplers need squares).
fn counts(ctx: &Ctx) -> Vec<u32> {
    let sides: Vec<u32> = ctx.pick(
        vec![4, 5, 6, 8, 10, 12, 16, 20, 24, 32],
        vec![4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 64],
    );
    sides.into_iter().map(|s| s * s).collect()
}

/// RMSE over the edge pixels for each count, the OLS slope of log RMSE on log N, and the
/// verdict. The slope's p-value is that of `(slope − theory)/se` under t with n − 2 df.
pub(crate) fn slope(ctx: &Ctx, sampler: &str, theory: f64, rival: f64) -> Case {
    let ns = counts(ctx);
    let mut points = Vec::new();
    let mut total = 0u64;
    let mut pixels = 0;
    for (k, &n) in ns.iter().enumerate() {
        let setup = edge_setup(sampler, n, ctx.sub_seed(k as u64));
        // A fixed subset keeps the cost flat in the profile: every other edge pixel.
        let list: Vec<_> = setup.pixels.iter().copied().step_by(2).collect();
        let est = render_list(&setup.scene, &list);
        let mse = est
            .iter()
            .zip(&list)
            .map(|(e, p)| (e - p.2).powi(2))
            .sum::<f64>()
            / est.len() as f64;
        points.push((n as f64, mse.sqrt()));
        total += n as u64 * list.len() as u64;
        pixels = list.len();
    }
    slope_verdict(
        &format!("{sampler}: RMSE vs spp on edge pixels"),
        sampler,
        points,
        theory,
        rival,
        ctx.alpha,
        &format!("{pixels} pixels"),
    )
    .samples(total)
}

/// The slope test on `(spp, RMSE)` points: the OLS slope of log RMSE on log spp, its t
/// confidence interval at level `1 − alpha` (n − 2 df), which must contain `theory` and
/// exclude `rival`; the p-value is that of `(slope − theory)/se`. Shared by the suite's cases
/// and `snell conformance check`. `what` ends the note (the pixels the RMSE is over).
pub(crate) fn slope_verdict(
    title: &str,
    label: &str,
    points: Vec<(f64, f64)>,
    theory: f64,
    rival: f64,
    alpha: f64,
    what: &str,
) -> Case {
    let counts: Vec<f64> = points.iter().map(|p| p.0).collect();
    let errors: Vec<f64> = points.iter().map(|p| p.1).collect();
    // Another renderer's images may give no fit (an RMSE of 0 or NaN): that fails the case.
    let fit = match snell_oracle::stats::loglog_fit(&counts, &errors) {
        Ok(fit) => fit,
        Err(e) => {
            let mut c = Case::custom(test::SLOPE_CI);
            c.oracle = theory;
            c.estimate = f64::NAN;
            c.alpha = alpha;
            c.pass = false;
            return c.note(format!("no log–log fit of the RMSE ({e}); {what}"));
        }
    };
    let check = fit
        .slope_check(1.0 - alpha, theory, rival)
        .expect("α in (0, 1)");
    let t = fit.slope_test(theory);
    let (lo, hi, contains, excludes) = (
        check.lower,
        check.upper,
        check.contains_theory,
        check.excludes_other,
    );
    let mut c = Case::custom(test::SLOPE_CI);
    c.oracle = theory;
    c.estimate = fit.slope;
    c.stderr = fit.slope_std_error;
    c.statistic = t.statistic;
    c.p_value = t.p_value;
    c.alpha = alpha;
    c.pass = contains && excludes;
    let ci = format!(
        "CI [{lo:.3}, {hi:.3}] {} {theory}, {} {rival}",
        if contains { "∋" } else { "∌" },
        if excludes { "∌" } else { "∋" },
    );
    c.note(if what.is_empty() {
        ci
    } else {
        format!("{ci}; {what}")
    })
    .plot(Plot {
        title: title.into(),
        x_label: "samples per pixel".into(),
        y_label: "RMSE".into(),
        series: vec![Series {
            name: format!("{label} (slope {:.3}, theory {theory})", fit.slope),
            points,
            fit: Some((fit.intercept, fit.slope)),
            joined: false,
        }],
    })
}
