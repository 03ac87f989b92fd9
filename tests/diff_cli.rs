//! `snell diff` and `snell fixtures` through the binary: exit statuses, file layouts written
//! with the `exr` crate directly (channel order, half floats, RGBA), PNG, JSON, error map,
//! stale references.

use exr::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn snell(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(args)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-diffcli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `snell diff A B --json JSON`, which must pass (exit 0); the JSON report.
fn passing_diff(a: &Path, b: &Path, json: &Path) -> serde_json::Value {
    let o = snell(&["diff", s(a), s(b), "--json", s(json)]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    serde_json::from_slice(&std::fs::read(json).unwrap()).unwrap()
}

/// A smooth 16×8 test pattern, exactly representable in half precision.
fn pattern(x: usize, y: usize, c: usize) -> f32 {
    ((x * 3 + y * 5 + c * 7) % 16) as f32 / 8.0
}

/// Write an EXR with the given channels (names in the given order), half or float.
fn write_layout(path: &Path, names: &[&str], half: bool, scale: f32) {
    let (w, h) = (16, 8);
    let chans: Vec<AnyChannel<FlatSamples>> = names
        .iter()
        .map(|n| {
            let c = match *n {
                "R" => 0,
                "G" => 1,
                "B" => 2,
                _ => 3,
            };
            let v: Vec<f32> = (0..w * h)
                .map(|i| {
                    if *n == "A" {
                        1.0
                    } else {
                        pattern(i % w, i / w, c) * scale
                    }
                })
                .collect();
            let samples = if half {
                FlatSamples::F16(v.iter().map(|&x| f16::from_f32(x)).collect())
            } else {
                FlatSamples::F32(v)
            };
            AnyChannel::new(*n, samples)
        })
        .collect();
    let layer = Layer::new(
        (w, h),
        LayerAttributes::default(),
        Encoding::FAST_LOSSLESS,
        // EXR stores channels sorted by name (B, G, R): position never means colour.
        AnyChannels::sort(chans.into_iter().collect()),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

#[test]
fn channels_are_matched_by_name_whatever_the_order_and_sample_type() {
    let a = tmp("rgb_f32.exr");
    let b = tmp("bgr_f16.exr");
    write_layout(&a, &["R", "G", "B"], false, 1.0);
    write_layout(&b, &["B", "R", "G"], true, 1.0);
    let v = passing_diff(&a, &b, &tmp("order.json"));
    assert_eq!(v["classic"]["max_abs"], 0.0);
    assert_eq!(v["verdict"], "PASS");
    assert_eq!(v["deciding"][0], "classic");
}

#[test]
fn size_or_channel_mismatch_exits_2_and_writes_nothing() {
    let a = tmp("m_rgb.exr");
    let b = tmp("m_rgba.exr");
    write_layout(&a, &["R", "G", "B"], false, 1.0);
    write_layout(&b, &["A", "B", "G", "R"], true, 1.0);
    let json = tmp("mismatch.json");
    let o = snell(&["diff", s(&a), s(&b), "--json", s(&json)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("channel mismatch"));
    assert!(!json.exists());
    let render = tmp("m_render.exr");
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/scenes/soft_shadow_64.json"
    );
    let r = snell(&["render", scene, "-o", s(&render), "--spp", "4", "-q"]);
    assert!(r.status.success());
    let o = snell(&["diff", s(&a), s(&render)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("size mismatch"));
    let o = snell(&["diff", s(&a), "/nonexistent.exr"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn idiff_thresholds_translate_one_to_one() {
    let a = tmp("t_ref.exr");
    let b = tmp("t_test.exr");
    write_layout(&a, &["R", "G", "B"], false, 1.0);
    write_layout(&b, &["R", "G", "B"], false, 1.01);
    // Differences up to 1.875 × 0.01: fail above 0.004 absolute (most pixels) → exit 1.
    let o = snell(&["diff", s(&a), s(&b), "--fail", "0.004"]);
    assert_eq!(o.status.code(), Some(1));
    // … but pass if 100 % may fail and no value exceeds the hard limit; warnings exit 0.
    let o = snell(&[
        "diff",
        s(&a),
        s(&b),
        "--fail",
        "0.004",
        "--failpercent",
        "100",
        "--hardfail",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("WARN"));
    // A relative threshold of 2 % lets every pixel through.
    let o = snell(&[
        "diff",
        s(&a),
        s(&b),
        "--fail",
        "0",
        "--failrelative",
        "0.02",
        "--warn",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("PASS"));
    let o = snell(&["diff", s(&a), s(&b), "--fail", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn png_pairs_use_ldr_flip_and_the_map_is_written() {
    let a = tmp("a.png");
    let b = tmp("b.png");
    let mk = |p: &Path, shift: u8| {
        let img = image::RgbImage::from_fn(32, 16, |x, y| {
            image::Rgb([(x * 8) as u8, (y * 16) as u8, 128u8.wrapping_add(shift)])
        });
        img.save(p).unwrap();
    };
    mk(&a, 0);
    mk(&b, 20);
    let map = tmp("map.png");
    let json = tmp("png.json");
    let o = snell(&["diff", s(&a), s(&b), "--map", s(&map), "--json", s(&json)]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["flip"]["mode"], "ldr");
    assert!(v["flip"]["mean"].as_f64().unwrap() > 0.01);
    let m = image::open(&map).unwrap();
    assert_eq!((m.width(), m.height()), (32, 16));
}

/// Two renders written by `snell render --variance` carry their degrees of freedom
/// (`snell:varianceDof`: 256 spp in 16 default batches of 4×4, so 15), and `snell diff`
/// refers the worst pixel to Student's t on them: 15 where TEST's variance is floored to REF's,
/// up to 30 (Welch–Satterthwaite of two 15s) where TEST's own is used.
#[test]
fn rendered_exrs_are_diffed_on_their_stated_degrees_of_freedom() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/soft_shadow_64.json");
    let (a, b, json) = (tmp("dof-a.exr"), tmp("dof-b.exr"), tmp("dof.json"));
    for (out, seed) in [(&a, "1"), (&b, "2")] {
        let o = snell(&[
            "render",
            s(&scene),
            "-o",
            s(out),
            "--spp",
            "256",
            "--seed",
            seed,
            "--variance",
            "-q",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let v = passing_diff(&a, &b, &json);
    let st = &v["stats"];
    let nu = st["max_z_dof"].as_f64().expect("the worst pixel's dof");
    assert!((15.0..=30.0).contains(&nu), "{nu}");
    assert!(st["max_abs_z"].as_f64().unwrap() < st["max_z_raw"].as_f64().unwrap().abs());
}

#[test]
fn fixtures_check_passes_then_reports_a_stale_reference() {
    let dir = tmp("fixtures");
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    let scene = dir.join("scenes/soft.json");
    let src = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/scenes/soft_shadow_64.json"
    );
    std::fs::copy(src, &scene).unwrap();
    let d = s(&dir);
    let g = snell(&["fixtures", "generate", "--dir", d, "--spp", "256", "-q"]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    assert!(dir.join("ref/soft.exr").exists() && dir.join("ref/soft.json").exists());
    let c = snell(&["fixtures", "check", "--dir", d, "--spp", "16", "-q"]);
    let out = String::from_utf8_lossy(&c.stdout);
    assert_eq!(c.status.code(), Some(0), "{out}");
    assert!(out.contains("soft") && out.contains("PASS"), "{out}");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, text.replace("[4, 4, 4]", "[4, 4, 4.1]")).unwrap();
    let c = snell(&["fixtures", "check", "--dir", d, "-q"]);
    assert_eq!(c.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&c.stdout).contains("STALE"));
    assert!(String::from_utf8_lossy(&c.stderr).contains("snell fixtures generate"));
    let c = snell(&["fixtures", "check", "--dir", d, "--allow-stale", "-q"]);
    assert_eq!(c.status.code(), Some(0));
}
