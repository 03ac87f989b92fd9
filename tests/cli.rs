//! The `snell` binary: outputs, exit statuses, and no half-written files.

use snell_core::output::read_exr;
use std::path::PathBuf;
use std::process::Command;

fn snell() -> Command {
    Command::new(env!("CARGO_BIN_EXE_snell"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn render_writes_an_exr_with_rgb_and_variance_channels() {
    let out = tmp("spheres.exr");
    let st = snell()
        .args([
            "render",
            "fixtures/scenes/spheres.json",
            "--spp",
            "4",
            "--variance",
            "--quiet",
            "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let img = read_exr(&out).unwrap();
    assert_eq!((img.width, img.height), (160, 120));
    let mut names: Vec<&str> = img.channels.iter().map(|(n, _)| n.as_str()).collect();
    names.sort();
    assert_eq!(
        names,
        ["B", "G", "R", "variance.B", "variance.G", "variance.R"]
    );
    let r = img.channel("R").unwrap();
    assert!(r.iter().all(|v| v.is_finite()) && r.iter().any(|&v| v > 0.0));
}

#[test]
fn render_writes_a_png_preview() {
    let out = tmp("mirror.png");
    let st = snell()
        .args([
            "render",
            "fixtures/scenes/mirror.json",
            "--spp",
            "1",
            "--quiet",
            "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let bad = tmp("bad.json");
    std::fs::write(
        &bad,
        "{\"camera\": {\"eye\": [0,0,1], \"look_at\": [0,0,0]}, \"render\": {\"spp\": ",
    )
    .unwrap();
    let cases: Vec<Vec<String>> = vec![
        vec!["render".into(), bad.display().to_string()],
        vec![
            "render".into(),
            "fixtures/scenes/does-not-exist.json".into(),
        ],
        vec![
            "render".into(),
            "fixtures/scenes/spheres.json".into(),
            "--spp".into(),
            "5".into(),
            "--sampler".into(),
            "jittered".into(),
        ],
        vec![
            "render".into(),
            "fixtures/scenes/spheres.json".into(),
            "--sampler".into(),
            "sobol".into(),
        ],
    ];
    for (k, args) in cases.iter().enumerate() {
        let out = tmp(&format!("never-{k}.exr"));
        let o = snell()
            .args(args)
            .arg("-o")
            .arg(&out)
            .arg("--quiet")
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(2),
            "case {k}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!out.exists(), "case {k} wrote a file");
        assert!(!o.stderr.is_empty());
    }
    let o = snell()
        .args(["render", "fixtures/scenes/spheres.json", "-o"])
        .arg(tmp("x.tiff"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn plan_describes_what_the_scene_needs_and_skips() {
    let o = snell()
        .args(["plan", "fixtures/scenes/mesh.json"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("81921 triangles"), "{text}");
    assert!(text.contains("pinhole (no lens samples)"), "{text}");
}

#[test]
fn instance_nesting_deeper_than_a_hit_can_record_is_a_clear_error() {
    let mut shapes = vec![
        r#""s0": {"type": "sphere", "center": [0,0,0], "radius": 1, "material": "m"}"#.to_string(),
    ];
    for k in 1..12 {
        shapes.push(format!(
            r#""s{k}": {{"type": "instance", "of": "s{}", "transform": [{{"scale": 1.1}}]}}"#,
            k - 1
        ));
    }
    let json = format!(
        r#"{{"camera": {{"eye": [0,0,5], "look_at": [0,0,0]}}, "materials": {{"m": {{"type": "diffuse", "albedo": [1,1,1]}}}},
        "shapes": {{{}}}, "objects": [{{"type": "instance", "of": "s11"}}]}}"#,
        shapes.join(",")
    );
    let scene = tmp("deep.json");
    std::fs::write(&scene, json).unwrap();
    let out = tmp("deep.exr");
    let o = snell()
        .args(["render"])
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("levels deep"), "{msg}");
    assert!(!out.exists());
}

#[test]
fn version_names_the_git_commit() {
    let out = snell().arg("--version").output().unwrap();
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    assert!(
        s.starts_with(&format!("snell {} (commit ", env!("CARGO_PKG_VERSION"))),
        "{s}"
    );
}

#[test]
fn validate_list_and_bad_shards_and_merges_are_errors_naming_them() {
    let out = snell()
        .args(["validate", "--list", "--only", "fresnel.*"])
        .output()
        .unwrap();
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    assert!(s.contains("fresnel.schlick.stochastic") && s.contains("null"));
    let out = snell()
        .args(["validate", "--calibrate", "--shard", "4/3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("4/3"));
    let bad = tmp("not-a-part.json");
    std::fs::write(&bad, "{}").unwrap();
    let out = snell()
        .arg("merge")
        .arg(&bad)
        .arg("-o")
        .arg(tmp("merged.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not-a-part.json"));
    assert!(!tmp("merged.json").exists());
}

#[test]
fn bench_error_runs_from_any_directory_and_writes_under_target() {
    let cwd = tmp("bench-cwd");
    std::fs::create_dir_all(&cwd).unwrap();
    let out = snell()
        .args([
            "bench",
            "error",
            "--width",
            "4",
            "--max-spp",
            "1",
            "--ref-spp",
            "1",
            "-q",
        ])
        .current_dir(&cwd)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(cwd.join("target/bench/error.csv")).unwrap();
    assert!(csv.starts_with("scene,variant,spp,seconds,rmse,rmse_raw\n"));
    assert_eq!(csv.lines().filter(|l| l.starts_with("glass,")).count(), 4);
    let svg = std::fs::read_to_string(cwd.join("target/bench/error.svg")).unwrap();
    assert!(svg.contains("soft_shadow: RMSE vs seconds"));
    assert!(!cwd.join("benchmarks").exists());
}

#[test]
fn diff_json_carries_the_provenance_block() {
    let reference = "tests/hostile/exr/ok.exr";
    let json = tmp("diff-provenance.json");
    let st = snell()
        .args(["diff", reference, reference, "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let p = &v["provenance"];
    assert_eq!(p["snell_version"], env!("CARGO_PKG_VERSION"));
    assert!(p["git_commit"].is_string() && p["host"].is_string());
    assert_eq!(p["command_line"][1], "diff");
    assert!(p["threads"].as_u64().is_some_and(|t| t >= 1));
}
