//! The validation suite end to end: the quick profile passes with the default seed, the JSON
//! report has docs/report-schema.md's schema (snapshot of a structured summary, never floating noise), the
//! HTML page is self-contained, and the suite has power: a 2% error in an oracle (or the
//! biased grid shadow estimator) is caught.

use snell_check::validate::areas::{
    antialiasing, beer, depth_of_field, glossy, instancing, motion_blur, soft_shadows,
};
use snell_check::validate::budget::{FAMILY_ALPHA, sidak};
use snell_check::validate::suite::{Ctx, Kind, Options, Profile, registry, run};
use snell_check::validate::{Report, html};
use std::sync::OnceLock;

fn quick() -> &'static Report {
    static R: OnceLock<Report> = OnceLock::new();
    R.get_or_init(|| run(&Options::new(Profile::Quick, 0), &|_, _| {}).unwrap())
}

#[test]
fn quick_suite_passes_with_the_default_seed() {
    let r = quick();
    assert!(r.all_passed(), "{}", r.table());
    assert!(r.cases.iter().all(|c| c.time_s >= 0.0 && c.samples > 0));
}

#[test]
fn json_report_has_designs_schema() {
    let r = quick();
    let v: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let case_keys: Vec<&str> = v["cases"][0]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    for c in v["cases"].as_array().unwrap() {
        for k in [
            "oracle",
            "estimate",
            "stderr",
            "statistic",
            "p_value",
            "alpha",
            "time_s",
        ] {
            assert!(c[k].is_number(), "{}: {k} is {:?}", c["id"], c[k]);
        }
        assert!(c["pass"].is_boolean() && c["samples"].is_u64());
    }
    let summary: Vec<serde_json::Value> = v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            serde_json::json!({"id": c["id"], "area": c["area"], "test": c["test"],
                               "pass": c["pass"], "budgeted": c["alpha"].as_f64() > Some(0.0)})
        })
        .collect();
    insta::assert_json_snapshot!(serde_json::json!({
        "keys": keys,
        "case_keys": case_keys,
        "profile": v["profile"],
        "seed": v["seed"],
        "summary": v["summary"],
        "cases": summary,
    }));
}

/// `--only` selects cases without changing any: each keeps its suite α, p-value and verdict.
#[test]
fn only_keeps_each_cases_suite_alpha_p_value_and_verdict() {
    let only = Options {
        only: Some("fresnel.*".into()),
        ..Options::new(Profile::Quick, 0)
    };
    let r = run(&only, &|_, _| {}).unwrap();
    assert!(r.cases.len() >= 2);
    for c in &r.cases {
        let s = quick().cases.iter().find(|s| s.id == c.id).unwrap();
        assert_eq!(
            (c.alpha, c.p_value, c.pass),
            (s.alpha, s.p_value, s.pass),
            "{}",
            c.id
        );
    }
    assert_eq!(r.provenance.only.as_deref(), Some("fresnel.*"));
}

#[test]
fn junit_report_has_one_testcase_per_case_and_the_provenance() {
    let r = quick();
    let x = snell_check::junit::to_xml("snell validate", &r.provenance, &r.junit_cases());
    assert_eq!(x.matches("<testcase ").count(), r.cases.len());
    assert!(x.contains("<property name=\"profile\" value=\"quick\"/>"));
    assert!(!x.contains("<failure"));
}

#[test]
fn every_design_area_has_a_case_and_alpha_is_the_sidak_share() {
    let r = quick();
    for area in [
        "fresnel",
        "beer",
        "refraction",
        "instancing",
        "csg",
        "antialiasing",
        "soft_shadows",
        "depth_of_field",
        "mirror",
        "glossy",
        "motion_blur",
        "bvh",
        "convergence",
        "stability",
    ] {
        assert!(r.cases.iter().any(|c| c.area == area), "no case for {area}");
    }
    let m = registry()
        .iter()
        .filter(|d| !d.full_only && d.kind != Kind::Deterministic)
        .count();
    let a = sidak(FAMILY_ALPHA, m);
    for c in &r.cases {
        assert!(c.alpha == 0.0 || (c.alpha - a).abs() < 1e-15, "{}", c.id);
    }
    assert_eq!(r.summary.family_alpha, FAMILY_ALPHA);
}

#[test]
fn html_page_is_self_contained_with_plots_and_images() {
    let page = html::page(quick());
    assert!(page.starts_with("<!DOCTYPE html>") && page.ends_with("</html>\n"));
    assert!(page.contains("<svg") && page.contains("data:image/png;base64,"));
    assert!(!page.contains("src=\"http") && !page.contains("href=\"http"));
}

fn ctx(seed: u64) -> Ctx {
    let m = registry()
        .iter()
        .filter(|d| !d.full_only && d.kind != Kind::Deterministic)
        .count();
    Ctx {
        profile: Profile::Quick,
        seed,
        alpha: sidak(FAMILY_ALPHA, m),
    }
}

/// A 2% error in the oracle must fail the case (power at the case's share of the budget).
#[test]
fn a_two_percent_oracle_error_is_caught() {
    let c = ctx(11);
    let wrong = 0.02;
    let results = [
        antialiasing::edge(&c, "jittered", wrong),
        antialiasing::edge(&c, "random", wrong),
        antialiasing::disk(&c, "jittered", wrong),
        beer::stochastic(&c, wrong),
        soft_shadows::pooled(&c, true, wrong),
        soft_shadows::per_point(&c, true, wrong),
        depth_of_field::edge(&c, "disk", wrong),
        glossy::glossy(&c, 0.8, 80.0, wrong),
        motion_blur::coverage(&c, wrong),
        instancing::silhouette(&c, wrong),
    ];
    for r in &results {
        assert!(!r.pass, "not caught: {} {:?}", r.note, r.p_value);
    }
    // The same calls with the true oracle pass.
    assert!(antialiasing::edge(&c, "jittered", 0.0).pass);
    assert!(beer::stochastic(&c, 0.0).pass);
}

/// The grid ("N point lights") shadow is biased and shown so; more points shrink the bias.
#[test]
fn the_grid_shadow_bias_is_caught_and_shrinks_with_more_points() {
    let coarse = soft_shadows::grid_biased(2);
    assert!(coarse.pass, "{}", coarse.note);
    let fine = soft_shadows::grid_biased(32);
    assert!(
        !fine.pass && fine.statistic < coarse.statistic / 10.0,
        "{}",
        fine.note
    );
}
