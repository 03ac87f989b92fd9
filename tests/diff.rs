//! `snell diff` on rendered and synthetic pairs: identical, re-rendered, biased, shifted,
//! blurred, NaN; the statistical power requirement; insta snapshots of rounded summaries.

use snell_check::diff::{
    DiffImage, DiffOptions, DiffReport, Thresholds, Verdict, VerdictMode, diff,
};
use snell_core::render::render;
use snell_core::scene::{Scene, load_and_validate};
use std::path::Path;

const SCENE: &str = "tests/scenes/soft_shadow_64.json";

/// Render the 64×64 soft-shadow scene at `spp` and `seed`.
fn rendered(spp: u32, seed: u64) -> DiffImage {
    rendered_in_batches(spp, seed, None)
}

/// [`rendered`] with `batch` samples per batch (`None`: the default).
fn rendered_in_batches(spp: u32, seed: u64, batch: Option<u32>) -> DiffImage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE);
    let mut desc = load_and_validate(&path).unwrap();
    desc.render.spp = spp;
    desc.render.seed = seed;
    desc.render.batch = batch;
    let scene = Scene::build(&desc, path.parent().unwrap()).unwrap();
    let film = render(&scene, &|| {});
    assert_eq!(film.non_finite, 0);
    DiffImage::from_film(&film)
}

fn reference() -> &'static DiffImage {
    static REF: std::sync::OnceLock<DiffImage> = std::sync::OnceLock::new();
    REF.get_or_init(|| rendered(1024, 0))
}

fn stats_diff(r: &DiffImage, t: &DiffImage) -> DiffReport {
    diff(r, t, &DiffOptions::default()).unwrap().report
}

/// Multiply radiance by `s` (variance by `s²`): a uniform energy change.
fn scaled(img: &DiffImage, s: f32) -> DiffImage {
    let mut o = img.clone();
    o.rgb.iter_mut().flatten().for_each(|v| *v *= s);
    if let Some(var) = o.variance.as_mut() {
        var.iter_mut().flatten().for_each(|v| *v *= s * s);
    }
    o
}

/// Shift right by one pixel (the left column repeats).
fn shifted(img: &DiffImage) -> DiffImage {
    let mut o = img.clone();
    for y in 0..img.height {
        for x in 1..img.width {
            o.rgb[y * img.width + x] = img.rgb[y * img.width + x - 1];
        }
    }
    o
}

/// 3×3 box blur (clamped at the border).
fn blurred(img: &DiffImage) -> DiffImage {
    let mut o = img.clone();
    let (w, h) = (img.width as i64, img.height as i64);
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0.0f32; 3];
            for (dx, dy) in (-1..=1).flat_map(|a| (-1..=1).map(move |b| (a, b))) {
                let (xx, yy) = ((x + dx).clamp(0, w - 1), (y + dy).clamp(0, h - 1));
                let p = img.rgb[(yy * w + xx) as usize];
                (0..3).for_each(|c| acc[c] += p[c] / 9.0);
            }
            o.rgb[(y * w + x) as usize] = acc;
        }
    }
    o
}

#[test]
fn identical_images_pass_every_check() {
    let r = reference();
    let rep = stats_diff(r, r);
    assert_eq!(rep.verdict, Verdict::Pass);
    assert_eq!(rep.classic.verdict, Verdict::Pass);
    assert_eq!(rep.flip.unwrap().mean, 0.0);
    assert_eq!(rep.stats.unwrap().pooled_z, 0.0);
}

#[test]
fn pooled_test_catches_a_two_percent_loss_and_passes_re_renders() {
    let r = reference();
    let mut passed = Vec::new();
    for seed in [1, 2, 3] {
        let t = rendered(64, seed);
        let rep = stats_diff(r, &t);
        let s = rep.stats.as_ref().unwrap();
        eprintln!(
            "re-render seed {seed}: pooled z {:+.3}, max|z| {:.2}",
            s.pooled_z, s.max_abs_z
        );
        assert_eq!(rep.verdict, Verdict::Pass, "{}", rep.summary_line());
        passed.push(t);
    }
    for t in &passed {
        let lossy = scaled(t, 0.98);
        let rep = stats_diff(r, &lossy);
        let s = rep.stats.as_ref().unwrap();
        eprintln!(
            "2% loss: pooled z {:+.3} (crit {:.2}), max|z| {:.2} (crit {:.2}), relative bias {:+.4}",
            s.pooled_z, s.pooled_critical, s.max_abs_z, s.max_z_critical, s.relative_bias
        );
        assert_eq!(rep.verdict, Verdict::Fail);
        assert!(
            !s.pass_pooled && s.pass_max_z,
            "the pooled test, not a pixel, must catch it"
        );
        assert!(
            (s.relative_bias + 0.02).abs() < 0.005,
            "{}",
            s.relative_bias
        );
    }
}

/// The default batches at 1024 spp are 16 batches of 8×8, whose variance has 15 degrees of
/// freedom: each pixel's z is referred to Student's t on the Welch–Satterthwaite dof of both
/// images' variances (15 each, so between 15 and 30), and honest re-renders pass.
#[test]
fn re_renders_in_16_batches_are_referred_to_student_t_and_pass() {
    let r = reference();
    assert_eq!(r.variance_dof, Some(15), "1024 spp in 16 default batches");
    for seed in [1, 2] {
        let t = rendered(1024, seed);
        let rep = stats_diff(r, &t);
        let json = serde_json::to_value(&rep).unwrap();
        let nu = json["stats"]["max_z_dof"]
            .as_f64()
            .expect("a dof for the worst pixel");
        let raw = json["stats"]["max_z_raw"].as_f64().unwrap().abs();
        let s = rep.stats.as_ref().unwrap();
        eprintln!(
            "seed {seed}: max|z| {:.2} = t {raw:.2} on {nu:.1} dof (critical {:.2})",
            s.max_abs_z, s.max_z_critical
        );
        assert!((15.0..=30.0).contains(&nu), "{nu}");
        assert!(s.max_abs_z < raw, "the normal equivalent of t is smaller");
        assert_eq!(rep.verdict, Verdict::Pass, "{}", rep.summary_line());
    }
}

#[test]
fn shifted_and_blurred_images_fail_on_local_z_and_flip() {
    let r = reference();
    let t = rendered(64, 1);
    let base_flip = stats_diff(r, &t).flip.unwrap().mean;
    for (what, img) in [("shift", shifted(&t)), ("blur", blurred(&t))] {
        let rep = stats_diff(r, &img);
        let s = rep.stats.as_ref().unwrap();
        eprintln!("{what}: {}", rep.summary_line());
        assert_eq!(rep.verdict, Verdict::Fail, "{what}");
        assert!(!s.pass_max_z, "{what}: a local difference");
        assert!(rep.flip.unwrap().mean > base_flip, "{what}: FLIP sees it");
    }
}

#[test]
fn nan_in_test_fails_whatever_the_mode() {
    let r = reference();
    let mut t = rendered(64, 1);
    t.rgb[100][1] = f32::NAN;
    t.rgb[200][0] = f32::INFINITY;
    for verdict in [VerdictMode::Auto, VerdictMode::Classic, VerdictMode::Stats] {
        let opts = DiffOptions {
            verdict,
            thresholds: Thresholds {
                fail: 1.0,
                warn: 1.0,
                ..Thresholds::default()
            },
            ..DiffOptions::default()
        };
        let rep = diff(r, &t, &opts).unwrap().report;
        assert_eq!(rep.verdict, Verdict::Fail);
        assert_eq!(rep.non_finite_test, 2);
    }
}

#[test]
fn size_and_channel_mismatches_are_errors() {
    let r = reference();
    let mut small = r.clone();
    small.width = 32;
    small.height = 128;
    assert!(diff(r, &small, &DiffOptions::default()).is_err());
    let mut rgba = r.clone();
    rgba.layout.push("A".into());
    rgba.alpha = Some(vec![1.0; r.pixels()]);
    let e = diff(r, &rgba, &DiffOptions::default()).unwrap_err();
    assert!(e.to_string().contains("channel mismatch"), "{e}");
}

#[test]
fn classic_thresholds_decide_without_variance_or_when_given() {
    let mut r = reference().clone();
    let t = scaled(&r, 1.001);
    let opts = DiffOptions {
        thresholds: Thresholds {
            fail: 0.01,
            ..Thresholds::default()
        },
        classic_explicit: true,
        ..DiffOptions::default()
    };
    let rep = diff(&r, &t, &opts).unwrap().report;
    assert_eq!(rep.deciding, vec!["stats", "classic"]);
    // 0.1 % is far below 0.01 absolute, but above the default warn of 1e-6: a warning.
    assert_eq!(rep.classic.verdict, Verdict::Warn);
    r.variance = None;
    let rep = diff(&r, &t, &DiffOptions::default()).unwrap().report;
    assert_eq!(rep.deciding, vec!["classic"]);
    assert!(rep.stats.is_none());
    assert_eq!(rep.verdict, Verdict::Fail);
}

/// Round every float to 4 significant digits, for stable snapshots.
fn rounded(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap();
            if x == 0.0 {
                return Value::from(0.0);
            }
            let digits = 3 - x.abs().log10().floor() as i32;
            let m = 10f64.powi(digits);
            Value::from((x * m).round() / m)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, x)| (k, rounded(x))).collect()),
        other => other,
    }
}

fn summary(rep: &DiffReport) -> serde_json::Value {
    let s = rep.stats.as_ref();
    let f = rep.flip.as_ref();
    rounded(serde_json::json!({
        "verdict": rep.verdict,
        "deciding": rep.deciding,
        "classic": {"verdict": rep.classic.verdict, "rmse": rep.classic.rmse,
                    "mean_abs": rep.classic.mean_abs, "max_abs": rep.classic.max_abs,
                    "relmse": rep.classic.relmse, "percent_failed": rep.classic.percent_failed},
        "stats": s.map(|s| serde_json::json!({"pooled_z": s.pooled_z, "max_abs_z": s.max_abs_z,
                    "pass_pooled": s.pass_pooled, "pass_max_z": s.pass_max_z,
                    "relative_bias": s.relative_bias})),
        "flip": f.map(|f| serde_json::json!({"mode": f.mode, "mean": f.mean, "p95": f.p95,
                    "exposure": f.exposure})),
    }))
}

#[test]
fn snapshots_of_fixed_pairs() {
    let r = reference();
    let t = rendered(64, 1);
    insta::assert_json_snapshot!("rerender_seed1", summary(&stats_diff(r, &t)));
    insta::assert_json_snapshot!("loss_2pct", summary(&stats_diff(r, &scaled(&t, 0.98))));
    insta::assert_json_snapshot!("shift_1px", summary(&stats_diff(r, &shifted(&t))));
}

/// The power table of docs/regression.md: pooled Z and the verdict for uniform losses of 0.5,
/// 1 and 2 % of a 64-spp render against the 1024-spp reference, with the default batches
/// (honest variance) and with one batch per pixel (the estimator before batches, whose `s²/n`
/// overstated the variance of stratified pixels), over seeds 1–3.
/// `cargo test --release --test diff -- --ignored --nocapture power_table`
#[test]
#[ignore = "measurement: cargo test --release --test diff -- --ignored --nocapture power_table"]
fn power_table() {
    for (what, one) in [("batches (honest)", false), ("one batch (before)", true)] {
        let b = |spp: u32| one.then_some(spp);
        let r = rendered_in_batches(1024, 0, b(1024));
        for seed in [1, 2, 3] {
            let t = rendered_in_batches(64, seed, b(64));
            let mut line = format!("{what:<20} seed {seed}:");
            for loss in [0.0f32, 0.005, 0.01, 0.02] {
                let rep = stats_diff(&r, &scaled(&t, 1.0 - loss));
                let s = rep.stats.as_ref().unwrap();
                line += &format!(
                    "  {:.1}% Z {:+.2} max|z| {:.2} {:?}",
                    loss * 100.0,
                    s.pooled_z,
                    s.max_abs_z,
                    rep.verdict
                );
            }
            eprintln!("{line}");
        }
    }
}

/// Calibration of the max-|z| test at the default batches: 128 honest re-renders at 64 and at
/// 256 spp (16 batches of 2×2 and of 4×4) against the 1024-spp reference (16 batches of 8×8).
/// Under H0 the Šidák-adjusted p of the largest |z| is uniform, or larger for a conservative
/// test; printed for each z referred to Student's t (the images' `variance_dof`) and taken as
/// normal (`variance_dof` dropped: the test before), with the KS test against uniform.
/// `cargo test --release --test diff -- --ignored --nocapture max_z_calibration`
#[test]
#[ignore = "measurement: cargo test --release --test diff -- --ignored --nocapture max_z_calibration"]
fn max_z_calibration() {
    let r = reference();
    let p_max = |a: &DiffImage, b: &DiffImage| {
        let v = serde_json::to_value(stats_diff(a, b)).unwrap();
        v["stats"]["max_z_p"].as_f64().unwrap()
    };
    for spp in [64, 256] {
        let (mut with_t, mut normal) = (Vec::new(), Vec::new());
        for seed in 1..=128 {
            let t = rendered(spp, seed);
            with_t.push(p_max(r, &t));
            let (mut r0, mut t0) = (r.clone(), t);
            (r0.variance_dof, t0.variance_dof) = (None, None);
            normal.push(p_max(&r0, &t0));
        }
        for (what, ps) in [("Student t", &mut with_t), ("normal", &mut normal)] {
            let ks = snell_oracle::stats::ks_uniform(ps).unwrap();
            ps.sort_by(f64::total_cmp);
            let below = |a: f64| ps.iter().filter(|&&p| p < a).count();
            eprintln!(
                "{spp} spp, {what:<9}: KS D {:.3} p {:.1e}; below 0.05: {}, below 0.001: {} of {}; smallest {:.4}",
                ks.statistic,
                ks.p_value,
                below(0.05),
                below(0.001),
                ps.len(),
                ps[0]
            );
        }
    }
}
