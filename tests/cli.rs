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

/// The summary line gives the whole time and, apart, the rendering's: its rate is the
/// samples over the rendering time alone (what `tools/mitsuba_race.py` reads), which cannot
/// exceed the whole.
#[test]
fn render_reports_the_rendering_time_apart_from_the_whole() {
    let out = tmp("spheres-summary.exr");
    let o = snell()
        .args(["render", "fixtures/scenes/spheres.json", "--spp", "4"])
        .args(["--threads", "1", "--quiet", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let line = String::from_utf8(o.stdout).unwrap();
    let num = |after: &str, before: &str| -> f64 {
        let rest = &line[line.find(after).unwrap_or_else(|| panic!("{line}")) + after.len()..];
        rest[..rest.find(before).unwrap()].trim().parse().unwrap()
    };
    let whole = num("seed 0, ", " s;");
    let rendering = num("rendering ", " s,");
    let rate = num(" s, ", " M samples/s");
    assert!(rendering > 0.0 && rendering <= whole + 0.005, "{line}");
    let samples = 160.0 * 120.0 * 4.0;
    // The printed seconds have 4 decimals and the rate 2: they agree to their rounding.
    let (fast, slow) = (rate + 0.005, (rate - 0.005).max(1e-9));
    let (lo, hi) = (samples / fast / 1e6, samples / slow / 1e6);
    assert!(rendering + 5e-5 >= lo && rendering - 5e-5 <= hi, "{line}");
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
    // The scene names no batch: its default, and the variance's degrees of freedom.
    assert!(text.contains("batches:"), "{text}");
}

/// `snell plan` states the default batch the scene's spp gives: 1024 jittered spp are 16
/// batches of 8×8 strata, 15 degrees of freedom.
#[test]
fn plan_states_the_default_batch_and_its_degrees_of_freedom() {
    let dir = std::env::temp_dir().join(format!("snell-plan-batch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.json");
    std::fs::write(
        &scene,
        r#"{"render": {"width": 4, "height": 4, "spp": 1024}, "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]}}"#,
    )
    .unwrap();
    let o = snell().arg("plan").arg(&scene).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains(
            "batches:       16 of 64 sample(s) (8×8 strata), variance of the mean on 15 dof"
        ),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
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
    // An output naming a part is refused before anything is read, and the part is kept.
    let out = snell()
        .arg("merge")
        .arg(&bad)
        .arg("-o")
        .arg(tmp("merged.json"))
        .arg("--junit")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refusing to overwrite an input"));
    assert_eq!(std::fs::read_to_string(&bad).unwrap(), "{}");
    // A shard has no calibration page to draw.
    let out = snell()
        .args([
            "validate",
            "--calibrate",
            "--seeds",
            "2",
            "--shard",
            "1/2",
            "--html",
        ])
        .arg(tmp("shard.html"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("snell merge"));
    assert!(!tmp("shard.html").exists());
}

#[test]
fn calibration_reports_land_together_and_the_page_is_drawn() {
    let (json, junit, html) = (tmp("cal.json"), tmp("cal.xml"), tmp("cal.html"));
    let out = snell()
        .args([
            "validate",
            "--calibrate",
            "--seeds",
            "2",
            "--only",
            "fresnel.schlick.*",
            "-q",
        ])
        .arg("--json")
        .arg(&json)
        .arg("--junit")
        .arg(&junit)
        .arg("--html")
        .arg(&html)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("snell validate --calibrate"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(v["calibration"].is_object());
    assert!(
        std::fs::read_to_string(&junit)
            .unwrap()
            .contains("<testsuite")
    );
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

#[test]
fn bench_render_reports_each_scene_at_each_thread_count_as_table_and_json() {
    let json = tmp("bench-render.json");
    let o = snell()
        .args([
            "bench",
            "render",
            "--scene",
            "tests/scenes/soft_shadow_64.json",
            "--scene",
            "fixtures/scenes/mirror.json",
            "--spp",
            "1",
            "--repeat",
            "2",
            "--threads",
            "1,2",
            "--quiet",
            "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = table.lines().filter(|l| l.contains(" 1 ")).collect();
    assert_eq!(lines.len(), 4, "{table}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    let got: Vec<(&str, u64, u64)> = rows
        .iter()
        .map(|r| {
            (
                r["scene"].as_str().unwrap(),
                r["threads"].as_u64().unwrap(),
                r["width"].as_u64().unwrap() * r["height"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            ("soft_shadow_64", 1, 4096),
            ("soft_shadow_64", 2, 4096),
            ("mirror", 1, 19200),
            ("mirror", 2, 19200)
        ]
    );
    for r in rows {
        let (best, worst) = (
            r["best_s"].as_f64().unwrap(),
            r["worst_s"].as_f64().unwrap(),
        );
        assert!(best > 0.0 && best <= worst, "{r}");
        let rate = r["width"].as_f64().unwrap() * r["height"].as_f64().unwrap() / best / 1e6;
        assert!((r["msamples_per_s"].as_f64().unwrap() / rate - 1.0).abs() < 1e-9);
    }
}

#[test]
fn bench_render_refuses_bad_scenes_and_input_outputs_before_any_work() {
    let json = tmp("bench-never.json");
    for args in [
        vec!["--scene", "fixtures/scenes/does-not-exist.json"],
        vec!["--scene", "fixtures/scenes/spheres.json", "--spp", "5"],
    ] {
        let o = snell()
            .args(["bench", "render", "--quiet", "--json"])
            .arg(&json)
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty() && o.stdout.is_empty(), "{args:?}");
        assert!(!json.exists(), "{args:?} wrote the report");
    }
    let o = snell()
        .args([
            "bench",
            "render",
            "--quiet",
            "--scene",
            "tests/scenes/soft_shadow_64.json",
        ])
        .args(["--json", "tests/scenes/soft_shadow_64.json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("refusing to overwrite an input"));
}

#[test]
fn conformance_reports_land_together_with_junit_and_the_commit() {
    let dir = tmp("conf-junit");
    let _ = std::fs::remove_dir_all(&dir);
    let st = snell()
        .args(["conformance", "export"])
        .arg(&dir)
        .args(["--format", "snell", "--quiet"])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    // An output naming the manifest is refused before anything is rendered.
    let manifest = dir.join("manifest.json");
    let before = std::fs::read(&manifest).unwrap();
    let st = snell()
        .args(["conformance", "run"])
        .arg(&dir)
        .args(["--renderer", "snell", "--quiet", "--junit"])
        .arg(&manifest)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    assert_eq!(std::fs::read(&manifest).unwrap(), before);
    let (json, junit) = (tmp("conf.json"), tmp("conf.xml"));
    let st = snell()
        .args(["conformance", "run"])
        .arg(&dir)
        .args(["--renderer", "snell", "--quiet", "--json"])
        .arg(&json)
        .arg("--junit")
        .arg(&junit)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cases = v["cases"].as_array().unwrap().len();
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<testcase").count(), cases);
    assert_eq!(
        v["provenance"]["git_commit"],
        serde_json::json!(env!("SNELL_GIT_COMMIT"))
    );
}
