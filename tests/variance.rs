//! The variance channel is honest: for every sampler, and with soft shadows, depth of field,
//! glossy reflection and motion blur active, two independent renders `a`, `b` of a scene differ
//! per pixel by what their variance channels say (docs/conventions.md#variance-of-the-mean).
//!
//! Statistic, per pixel `i` (channels summed, so pixels are the independent units):
//! `D_i = Σ_c (a − b)²` and `V_i = Σ_c (var_a + var_b)`. An honest channel has
//! `E[D_i] = E[V_i]`, so the ratio `Q = ΣD / ΣV` (the χ²/dof of the re-render with the
//! variance pooled over the image) is ≈ 1, and `Z = Σ(D − V) / √Σ(D − V)²` is standard normal
//! by the CLT over pixels, whatever the per-pixel distributions (a 16-sample pixel at an edge
//! is far from normal, so a χ²_N interval for Σz² would be decided by the tails, not the
//! variance). The old channel (`s²/n` of stratified samples) had Q = 0.036 on
//! tests/scenes/soft_shadow_64.json and fails this by Z ≪ −10.
//!
//! The heavier sweep (more seeds, sizes and spp) is `#[ignore]`d:
//! `cargo test --release --test variance -- --ignored --nocapture`.

use snell_core::render::{Film, render};
use snell_core::scene::{Scene, parse_and_validate};
use std::path::Path;

/// Two-sided level of each configuration's test. The suite below runs about 20
/// configurations at fixed seeds; 1e-4 each keeps the whole file's false-alarm chance near
/// 2e-3 (Bonferroni), while the old estimator is off by |Z| > 10.
const ALPHA: f64 = 1e-4;
/// `Φ⁻¹(1 − ALPHA/2)` ≈ 3.89.
fn z_critical() -> f64 {
    snell_oracle::stats::normal_upper_quantile(ALPHA / 2.0)
}

/// The pieces of a test scene (a floor, a ball, a block; lights and camera by feature).
#[derive(Clone, Copy)]
struct Features {
    soft: bool,
    dof: bool,
    glossy: bool,
    motion: bool,
}

const NONE: Features = Features {
    soft: false,
    dof: false,
    glossy: false,
    motion: false,
};

fn scene_json(f: Features, sampler: &str, spp: u32, size: u32, seed: u64) -> String {
    let lens = if f.dof {
        r#", "lens": {"shape": "disk", "size": 0.3, "focus_distance": 4}"#
    } else {
        ""
    };
    let shutter = if f.motion {
        r#", "shutter": [0, 1]"#
    } else {
        ""
    };
    let light = if f.soft {
        r#"{"type": "parallelogram", "corner": [-0.8, 2.5, -0.8], "edge_a": [1.6, 0, 0], "edge_b": [0, 0, 1.6], "radiance": [4, 4, 4]}"#
    } else {
        r#"{"type": "point", "position": [1, 4, 3], "intensity": [40, 40, 40]}"#
    };
    let ball = if f.glossy { "shiny" } else { "red" };
    let mover = if f.motion {
        r#"{"type": "moving_sphere", "center0": [-1.1, 0.4, 0.6], "center1": [-0.4, 0.6, 0.6], "radius": 0.35, "material": "red"}"#
    } else {
        r#"{"type": "sphere", "center": [-0.8, 0.35, 0.6], "radius": 0.35, "material": "red"}"#
    };
    format!(
        r#"{{
  "render": {{"width": {size}, "height": {size}, "spp": {spp}, "sampler": "{sampler}", "seed": {seed}, "max_depth": 3}},
  "camera": {{"eye": [0, 2.0, 3.6], "look_at": [0, 0.3, 0], "up": [0, 1, 0], "vfov": 45{lens}{shutter}}},
  "background": [0.3, 0.35, 0.5],
  "materials": {{
    "floor": {{"type": "diffuse", "albedo": [0.7, 0.7, 0.7]}},
    "red": {{"type": "diffuse", "albedo": [0.8, 0.25, 0.2]}},
    "shiny": {{"type": "glossy", "reflectance": [0.9, 0.9, 0.9], "blur": 0.3}}
  }},
  "lights": [{light}],
  "objects": [
    {{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}},
    {{"type": "sphere", "center": [0.2, 0.6, 0], "radius": 0.5, "material": "{ball}"}},
    {mover},
    {{"type": "box", "min": [0.6, 0, 0.5], "max": [1.0, 0.5, 0.9], "material": "red"}}
  ]
}}"#
    )
}

fn render_json(text: &str) -> Film {
    let desc = parse_and_validate(text).unwrap();
    let scene = Scene::build(&desc, Path::new(".")).unwrap();
    let film = render(&scene, &|| {});
    assert_eq!(film.non_finite, 0);
    film
}

/// `(Q, Z)` of two renders, and the number of pixels with nonzero variance.
fn honesty(a: &Film, b: &Film) -> (f64, f64, usize) {
    let (mut sd, mut sv, mut s2, mut used) = (0.0, 0.0, 0.0, 0);
    for k in 0..a.mean.len() {
        let d = (a.mean[k] - b.mean[k]).length_squared();
        let v = (a.var_of_mean[k] + b.var_of_mean[k]).element_sum();
        if v > 0.0 {
            used += 1;
        }
        sd += d;
        sv += v;
        s2 += (d - v) * (d - v);
    }
    let z = if s2 > 0.0 { (sd - sv) / s2.sqrt() } else { 0.0 };
    (sd / sv, z, used)
}

/// Renders at seeds `2s + 1` and `2s + 2` for each `s < pairs`, pooled: `(Q, Z)`.
fn pooled(f: Features, sampler: &str, spp: u32, size: u32, pairs: u64) -> (f64, f64) {
    let (mut sd, mut sv, mut s2) = (0.0, 0.0, 0.0);
    for s in 0..pairs {
        let a = render_json(&scene_json(f, sampler, spp, size, 2 * s + 1));
        let b = render_json(&scene_json(f, sampler, spp, size, 2 * s + 2));
        for k in 0..a.mean.len() {
            let d = (a.mean[k] - b.mean[k]).length_squared();
            let v = (a.var_of_mean[k] + b.var_of_mean[k]).element_sum();
            sd += d;
            sv += v;
            s2 += (d - v) * (d - v);
        }
    }
    (sd / sv, (sd - sv) / s2.sqrt())
}

fn assert_honest(what: &str, f: Features, sampler: &str, spp: u32, size: u32, pairs: u64) {
    let (q, z) = pooled(f, sampler, spp, size, pairs);
    eprintln!("{what:<28} {sampler:<8} spp {spp:>4}: Q = χ²/dof = {q:.3}, Z = {z:+.2}");
    assert!(
        z.abs() <= z_critical(),
        "{what}, {sampler} at {spp} spp: re-renders differ by {q:.3}× what the variance \
         channel says (Z = {z:+.2}, |Z| must stay ≤ {:.2})",
        z_critical()
    );
}

const FEATURES: [(&str, Features); 5] = [
    ("soft shadows", Features { soft: true, ..NONE }),
    ("depth of field", Features { dof: true, ..NONE }),
    (
        "glossy",
        Features {
            glossy: true,
            ..NONE
        },
    ),
    (
        "motion blur",
        Features {
            motion: true,
            ..NONE
        },
    ),
    (
        "all four",
        Features {
            soft: true,
            dof: true,
            glossy: true,
            motion: true,
        },
    ),
];

#[test]
fn jittered_re_renders_differ_by_what_the_variance_says() {
    for (what, f) in FEATURES {
        assert_honest(what, f, "jittered", 16, 24, 2);
    }
    assert_honest("antialiasing only", NONE, "jittered", 64, 24, 1);
}

#[test]
fn random_re_renders_differ_by_what_the_variance_says() {
    for (what, f) in FEATURES {
        assert_honest(what, f, "random", 16, 24, 2);
    }
    assert_honest("antialiasing only", NONE, "random", 10, 24, 2);
}

/// The regular sampler's positions are fixed, so a pixel varies only through its random
/// dimensions; its batches are interleaved sub-grids whose quadratures differ, and that spread
/// enters the batch estimate: the channel can only overstate (Q = 0.63 with soft shadows at 16
/// spp here). The test is one-sided: the channel must never understate.
#[test]
fn regular_re_renders_never_differ_by_more_than_the_variance_says() {
    for (what, f) in FEATURES {
        let (q, z) = pooled(f, "regular", 16, 24, 2);
        eprintln!("{what:<28} regular  spp   16: Q = χ²/dof = {q:.3}, Z = {z:+.2}");
        assert!(
            z <= z_critical(),
            "{what}, regular: re-renders differ by {q:.3}× what the variance says (Z = {z:+.2})"
        );
    }
}

#[test]
fn a_regular_scene_without_random_dimensions_is_exact_and_seed_independent() {
    let a = render_json(&scene_json(NONE, "regular", 16, 24, 1));
    let b = render_json(&scene_json(NONE, "regular", 16, 24, 2));
    assert!(a.var_of_mean.iter().all(|v| *v == glam::DVec3::ZERO));
    assert_eq!(
        a.mean, b.mean,
        "a deterministic estimator gives the same bits"
    );
    let (_, _, used) = honesty(&a, &b);
    assert_eq!(used, 0);
}

#[test]
fn one_batch_overstates_the_variance_of_stratified_pixels() {
    // The estimator this file replaces: one batch, s²/n of the stratified samples. Q far
    // below 1 is the issue-18 defect the batches fix, so this also shows the test has power.
    let f = Features { soft: true, ..NONE };
    let text = |seed| {
        scene_json(f, "jittered", 64, 24, seed)
            .replace(r#""max_depth": 3"#, r#""max_depth": 3, "batch": 64"#)
    };
    let (q, z, _) = honesty(&render_json(&text(1)), &render_json(&text(2)));
    eprintln!("one batch of 64: Q = {q:.3}, Z = {z:+.2}");
    assert!(q < 0.5 && z < -z_critical(), "Q = {q}, Z = {z}");
}

/// `tests/scenes/soft_shadow_64.json` (the issue-18 measurement) with `sampler` and `batch`
/// (`None`: the default), seeds 1 and 2: `(Q, Z)`.
fn soft_shadow_64(sampler: &str, batch: Option<u32>) -> (f64, f64) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/scenes/soft_shadow_64.json"
    ))
    .unwrap();
    let at = |seed: u64| {
        let b = batch.map_or(String::new(), |b| format!(r#", "batch": {b}"#));
        let t = text.replace(
            r#""sampler": "jittered", "seed": 0"#,
            &format!(r#""sampler": "{sampler}", "seed": {seed}{b}"#),
        );
        assert_ne!(t, text);
        render_json(&t)
    };
    let (q, z, _) = honesty(&at(1), &at(2));
    eprintln!("soft_shadow_64 {sampler} batch {batch:?}: Q = {q:.3}, Z = {z:+.2}");
    (q, z)
}

#[test]
fn soft_shadow_64_is_honest_now_and_was_not_with_one_batch() {
    for sampler in ["jittered", "random"] {
        let (_, z) = soft_shadow_64(sampler, None);
        assert!(z.abs() <= z_critical(), "{sampler}: Z = {z}");
        // One batch of 64: the estimator before batches (the random sampler's light set was
        // stratified too, which is why its s²/n also overstated).
        let (q, z) = soft_shadow_64(sampler, Some(64));
        assert!(
            q < 0.5 && z < -z_critical(),
            "{sampler}, one batch: Q = {q}, Z = {z}"
        );
    }
}

#[test]
#[ignore = "sweep: cargo test --release --test variance -- --ignored --nocapture"]
fn sweep_of_samplers_spp_and_features() {
    for sampler in ["jittered", "random", "regular"] {
        for spp in [4, 16, 64, 256] {
            for (what, f) in FEATURES {
                assert_honest(what, f, sampler, spp, 48, 4);
            }
        }
    }
}
