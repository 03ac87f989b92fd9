//! `snell conformance` end to end through the binary: snell passes through the export → render
//! → check path with the same statistics as `snell validate` at the same seed, a mutant of the
//! catalogue fails through it, a command-template renderer works, and bad renders are bad
//! input (exit 2).

use snell_check::validate::budget::{FAMILY_ALPHA, sidak};
use snell_check::validate::suite::{Options, Profile, registry, run_one};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-conformance-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn snell(args: &[&str]) -> Output {
    Command::new(SNELL).args(args).output().expect("snell runs")
}

fn export(dir: &Path) -> serde_json::Value {
    let out = snell(&["conformance", "export", dir.to_str().unwrap(), "-q"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

fn report(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn snell_passes_through_conformance_with_validates_statistics_and_a_mutant_fails() {
    let dir = tmp("snell");
    let manifest = export(&dir);
    let ids: Vec<&str> = manifest["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert!(
        ids.contains(&"antialiasing.disk.jittered") && ids.len() >= 3,
        "{ids:?}"
    );
    // Nothing silently dropped: every quick case is exported or listed with a reason.
    let listed = ids.len() + manifest["unsupported"].as_array().unwrap().len();
    let quick = registry().iter().filter(|d| !d.full_only).count();
    assert_eq!(listed, quick);

    let json = dir.join("report.json");
    let out = snell(&[
        "conformance",
        "run",
        dir.to_str().unwrap(),
        "--renderer",
        "snell",
        "-q",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let got = report(&json);

    // The same cases through `snell validate`'s own code at the same seed and α.
    let opts = Options {
        profile: Profile::Quick,
        seed: 0,
        only: None,
        budget: Default::default(),
    };
    let alpha = sidak(FAMILY_ALPHA, ids.len());
    for c in got["cases"].as_array().unwrap() {
        let id = c["id"].as_str().unwrap();
        let def = registry().into_iter().find(|d| d.id == id).unwrap();
        let v = run_one(&def, &opts, alpha);
        let (est, se) = (
            c["estimate"].as_f64().unwrap(),
            c["stderr"].as_f64().unwrap(),
        );
        // The EXR stores f32: pixel values agree to f32 rounding, far below one stderr.
        assert!(
            (est - v.estimate).abs() < 1e-3 * v.stderr,
            "{id}: {est} vs {}",
            v.estimate
        );
        assert!(
            (se - v.stderr).abs() < 1e-3 * v.stderr,
            "{id}: {se} vs {}",
            v.stderr
        );
        assert_eq!(c["pass"].as_bool().unwrap(), v.pass, "{id}");
        assert_eq!(c["samples"].as_u64().unwrap(), v.samples, "{id}");
    }

    // A mutant of the catalogue in an exportable area fails through the same path, by the
    // case that poses it.
    let json = dir.join("mutant.json");
    let out = snell(&[
        "conformance",
        "run",
        dir.to_str().unwrap(),
        "--renderer",
        "snell",
        "-q",
        "--mutant",
        "motion-bounds-t0",
        "--renders",
        dir.join("mutant").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let failed: Vec<String> = report(&json)["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| !c["pass"].as_bool().unwrap())
        .map(|c| c["id"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(failed, ["motion_blur.sphere.coverage"]);

    // Bad input: a render of the wrong size is exit 2, naming the file.
    let first = &manifest["cases"][0]["replicates"][0]["render"];
    let victim = dir.join("renders").join(first.as_str().unwrap());
    let other = &manifest["cases"][2]["replicates"][0]["render"];
    std::fs::copy(dir.join("renders").join(other.as_str().unwrap()), &victim).unwrap();
    let out = snell(&[
        "conformance",
        "check",
        dir.to_str().unwrap(),
        "--renders",
        dir.join("renders").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("r0.exr") && err.contains("the manifest says"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_command_template_renderer_is_run_per_scene_and_checked() {
    let dir = tmp("template");
    export(&dir);
    let template = format!("{SNELL} render {{scene}} -o {{out}} --spp {{spp}} --seed {{seed}} -q");
    let out = snell(&[
        "conformance",
        "run",
        dir.to_str().unwrap(),
        "--renderer",
        &template,
        "-q",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A renderer that writes nothing is bad input.
    let none = dir.join("none");
    let out = snell(&[
        "conformance",
        "run",
        dir.to_str().unwrap(),
        "--renderer",
        "true {scene} {out}",
        "-q",
        "--renders",
        none.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
