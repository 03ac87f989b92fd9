//! Convergence rates (FCG 13.4.1; Mitchell 1996, "Consequences of stratified sampling in
//! graphics"): on pixels crossed by a straight edge, the RMS error of random sampling falls as
//! `N^{-1/2}` and that of jittered sampling as `N^{-3/4}`. The log–log slope of RMSE against
//! spp is fitted by least squares; its t confidence interval at the case's level must contain
//! its own theory and exclude the other sampler's.

use super::antialiasing::{edge_setup, render_list};
use crate::validate::case::{Case, Plot, Series, test};
use crate::validate::stat;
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
    let counts: Vec<f64> = points.iter().map(|p| p.0).collect();
    let errors: Vec<f64> = points.iter().map(|p| p.1).collect();
    let fit = stat::loglog(&counts, &errors);
    let check = fit
        .slope_check(1.0 - ctx.alpha, theory, rival)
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
    c.alpha = ctx.alpha;
    c.pass = contains && excludes;
    c.samples(total)
        .note(format!(
            "CI [{lo:.3}, {hi:.3}] {} {theory}, {} {rival}; {pixels} pixels",
            if contains { "∋" } else { "∌" },
            if excludes { "∌" } else { "∋" },
        ))
        .plot(Plot {
            title: format!("{sampler}: RMSE vs spp on edge pixels"),
            x_label: "samples per pixel".into(),
            y_label: "RMSE".into(),
            series: vec![Series {
                name: format!("{sampler} (slope {:.3}, theory {theory})", fit.slope),
                points,
                fit: Some((fit.intercept, fit.slope)),
                joined: false,
            }],
        })
}
