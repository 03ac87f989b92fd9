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

/// `snell conformance run DIR --renderer R -q --json DIR/NAME.json [extra…]`: the exit code
/// and the JSON report (when one was written).
fn run(dir: &Path, renderer: &str, name: &str, extra: &[&str]) -> (Option<i32>, serde_json::Value) {
    let json = dir.join(format!("{name}.json"));
    let d = dir.to_str().unwrap();
    let mut args = vec![
        "conformance",
        "run",
        d,
        "--renderer",
        renderer,
        "-q",
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = snell(&args);
    let report = std::fs::read_to_string(&json)
        .ok()
        .map_or(serde_json::Value::Null, |t| {
            serde_json::from_str(&t).unwrap()
        });
    if out.status.code() == Some(2) {
        eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    }
    (out.status.code(), report)
}

/// The ids of the failed cases of a report.
fn failed(report: &serde_json::Value) -> Vec<String> {
    report["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| !c["pass"].as_bool().unwrap())
        .map(|c| c["id"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn snell_passes_through_conformance_with_validates_statistics_and_a_mutant_fails() {
    let dir = tmp("snell");
    let manifest = export(&dir);
    let cases = manifest["cases"].as_array().unwrap();
    let ids: Vec<&str> = cases.iter().map(|c| c["id"].as_str().unwrap()).collect();
    for id in [
        "antialiasing.disk.jittered",
        "beer.slab.stochastic",
        "csg.lens_bite.mask_image",
        "depth_of_field.disk.edge_image",
        "fresnel.exact.stochastic",
        "instancing.ellipse.silhouette",
        "refraction.sphere.furnace",
        "soft_shadows.penumbra.image",
    ] {
        assert!(ids.contains(&id), "{id} not exported: {ids:?}");
    }
    // Nothing silently dropped: every quick case is exported or listed with a reason.
    let listed = ids.len() + manifest["unsupported"].as_array().unwrap().len();
    let quick = registry().iter().filter(|d| !d.full_only).count();
    assert_eq!(listed, quick);

    let (code, got) = run(&dir, "snell", "report", &[]);
    assert_eq!(code, Some(0), "{got}");

    // The same cases through `snell validate`'s own code at the same seed and α; the profile
    // tests (`ID.profile`) are conformance's own and must pass too.
    let opts = Options {
        profile: Profile::Quick,
        seed: 0,
        only: None,
        budget: Default::default(),
    };
    let profiles = cases.iter().filter(|c| !c["profile"].is_null()).count();
    let alpha = sidak(FAMILY_ALPHA, ids.len() + profiles);
    assert_eq!(cases[0]["alpha"].as_f64().unwrap(), alpha);
    let mut compared = 0;
    for c in got["cases"].as_array().unwrap() {
        let id = c["id"].as_str().unwrap();
        assert!(c["pass"].as_bool().unwrap(), "{id}: {c}");
        let Some(def) = registry().into_iter().find(|d| d.id == id) else {
            assert!(id.ends_with(".profile"), "{id}");
            assert_eq!(c["test"], "profile_chi2");
            continue;
        };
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
        assert_eq!(c["test"].as_str().unwrap(), v.test, "{id}");
        assert_eq!(c["pass"].as_bool().unwrap(), v.pass, "{id}");
        assert_eq!(c["samples"].as_u64().unwrap(), v.samples, "{id}");
        compared += 1;
    }
    assert_eq!(compared, ids.len());

    // Mutants of the catalogue in exportable areas fail through the same path, by the cases
    // that pose them.
    for (mutant, want) in [
        ("motion-bounds-t0", &["motion_blur.sphere.coverage"][..]),
        // Beer's law on the segment outside: the slab and the furnace sphere, whose camera
        // rays travel 4 units of air before they meet it.
        (
            "beer-entering",
            &["beer.slab.stochastic", "refraction.sphere.furnace"][..],
        ),
        // Area radiance read as exitance in direct lighting: only the diffuse floor of the
        // penumbra and unoccluded images is lit directly (the other cases see their lights
        // along camera, reflected or refracted rays).
        (
            "light-radiance-over-pi",
            &[
                "soft_shadows.penumbra.image",
                "soft_shadows.unoccluded.image",
            ][..],
        ),
        // The disk lens's diameter used as its radius: only the defocused edge has a lens.
        (
            "lens-disk-size-as-radius",
            &["depth_of_field.disk.edge_image"][..],
        ),
    ] {
        let renders = dir.join(mutant);
        let (code, report) = run(
            &dir,
            "snell",
            mutant,
            &["--mutant", mutant, "--renders", renders.to_str().unwrap()],
        );
        assert_eq!(code, Some(1), "{mutant}");
        let failed = failed(&report);
        for id in want {
            assert!(failed.iter().any(|f| f == id), "{mutant}: {failed:?}");
        }
        assert!(
            failed.iter().all(|f| want.iter().any(|w| f.starts_with(w))),
            "{mutant}: {failed:?}"
        );
    }

    // Bad input: a render of the wrong size is exit 2, naming the file.
    let size = |k: usize| cases[k]["width"].as_u64().unwrap();
    let other = (1..cases.len()).find(|&k| size(k) != size(0)).unwrap();
    let render = |k: usize| {
        dir.join("renders")
            .join(cases[k]["replicates"][0]["render"].as_str().unwrap())
    };
    std::fs::copy(render(other), render(0)).unwrap();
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
    let (code, report) = run(&dir, &template, "template", &[]);
    assert_eq!(code, Some(0), "{report}");
    // Renders with variance channels: the pooled tests take their standard error from them
    // (snell's variance of a jittered pixel is conservative, so they still pass), the others
    // from the spread between pixels as before.
    // (`--variance` needs 2 samples or more: the one-sample cases render without it.)
    let with_var = format!(
        "v=; if [ {{spp}} -gt 1 ]; then v=--variance; fi; {SNELL} render {{scene}} -o {{out}} \
         --spp {{spp}} --seed {{seed}} -q $v"
    );
    let renders = dir.join("var");
    let (code, var) = run(
        &dir,
        &with_var,
        "var",
        &["--renders", renders.to_str().unwrap()],
    );
    assert_eq!(code, Some(0), "{var}");
    for (a, b) in report["cases"]
        .as_array()
        .unwrap()
        .iter()
        .zip(var["cases"].as_array().unwrap())
    {
        let id = a["id"].as_str().unwrap();
        let from_var = b["note"].as_str().unwrap().contains("variance channels");
        if a["test"] == "pooled_z" {
            assert!(from_var, "{id}: {b}");
            assert_ne!(a["stderr"], b["stderr"], "{id}");
            let (ea, eb) = (
                a["estimate"].as_f64().unwrap(),
                b["estimate"].as_f64().unwrap(),
            );
            assert!((ea - eb).abs() < 1e-12, "{id}: {ea} vs {eb}");
        } else {
            assert!(!from_var, "{id}: {b}");
        }
    }
    // A renderer that writes nothing is bad input.
    let none = dir.join("none");
    let (code, _) = run(
        &dir,
        "true {scene} {out}",
        "none",
        &["--renders", none.to_str().unwrap()],
    );
    assert_eq!(code, Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
