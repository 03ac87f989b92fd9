//! The mutant catalogue's power, in cargo test: a handful of injected chapter-13 bugs must each
//! be caught by the case that targets it (exit 1), while the unmodified tracer passes the same
//! cases (exit 0). Each run is its own `snell` process, because a mutant is a process-global
//! selection. The whole catalogue (`snell validate --mutants`) runs in `tools/test.sh`.

use std::process::Command;

fn validate(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["validate", "--quiet"])
        .args(args)
        .output()
        .expect("snell runs");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap_or(-1), text)
}

/// (mutant, a case that must catch it).
const SAMPLE: [(&str, &str); 11] = [
    ("schlick-inside-cosine", "fresnel.schlick.leaving"),
    ("no-tir", "stability.tir.critical"),
    ("unshuffled", "soft_shadows.sample_sets.decorrelated"),
    ("no-csg-tolerance", "stability.csg.coincident"),
    ("regular-corner", "antialiasing.regular.exact"),
    ("shutter-unscaled", "motion_blur.shutter.offset"),
    (
        "light-edges-perpendicular",
        "soft_shadows.sheared.per_point",
    ),
    ("mirror-reflectance-twice", "mirror.reflectance.exact"),
    ("shared-shuffle", "soft_shadows.sample_sets.decorrelated"),
    ("glossy-frame-normal", "glossy.area_light.corner"),
    ("csg-no-flip", "refraction.csg.f64_trace"),
];

#[test]
fn sampled_mutants_are_caught_and_the_unmodified_tracer_passes() {
    for (mutant, case) in SAMPLE {
        let (code, text) = validate(&["--only", case]);
        assert_eq!(code, 0, "unmodified tracer fails {case}:\n{text}");
        let (code, text) = validate(&["--only", case, "--mutant", mutant]);
        assert_eq!(code, 1, "{mutant} not caught by {case}:\n{text}");
        assert!(text.contains(&format!("mutant {mutant} caught")), "{text}");
    }
}

#[test]
fn mutant_list_names_every_mutant_and_unknown_names_exit_2() {
    let (code, text) = validate(&["--mutant", "list"]);
    assert_eq!(code, 0);
    assert!(text.lines().count() >= 15, "{text}");
    for (m, _) in SAMPLE {
        assert!(text.lines().any(|l| l == m), "{m} missing from:\n{text}");
    }
    let (code, text) = validate(&["--mutant", "no-such-bug"]);
    assert_eq!(code, 2);
    assert!(text.contains("unknown mutant"), "{text}");
}
