//! `snell fixtures generate|check` with each scene's own settings: exact fixtures compared bit
//! for bit, statistical ones with the honest variance; the reference EXR's hash; and `snell
//! merge` of `fixtures check --shard I/N` parts equal to one run for several N.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn snell(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn scene(sampler: &str, spp: u32, light: &str, lens: &str) -> String {
    format!(
        r#"{{
  "render": {{"width": 16, "height": 16, "spp": {spp}, "sampler": "{sampler}", "seed": 0, "max_depth": 2}},
  "camera": {{"eye": [0, 2.2, 3.6], "look_at": [0, 0.3, 0], "up": [0, 1, 0], "vfov": 50{lens}}},
  "background": [0.05, 0.05, 0.08],
  "materials": {{"floor": {{"type": "diffuse", "albedo": [0.7, 0.7, 0.7]}},
                 "red": {{"type": "diffuse", "albedo": [0.8, 0.25, 0.2]}}}},
  "lights": [{light}],
  "objects": [
    {{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}},
    {{"type": "sphere", "center": [0, 0.6, 0], "radius": 0.5, "material": "red"}}
  ]
}}"#
    )
}

const AREA: &str = r#"{"type": "parallelogram", "corner": [-0.8, 2.5, -0.8], "edge_a": [1.6, 0, 0], "edge_b": [0, 0, 1.6], "radiance": [4, 4, 4]}"#;
const POINT: &str = r#"{"type": "point", "position": [1, 4, 3], "intensity": [40, 40, 40]}"#;
const LENS: &str = r#", "lens": {"shape": "disk", "size": 0.3, "focus_distance": 4}"#;

/// A fixtures directory of four small scenes: exact (regular, point light), and statistical
/// jittered soft shadows, random with a lens, regular with soft shadows.
fn fixtures(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-fx-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    for (file, text) in [
        ("exact", scene("regular", 4, POINT, "")),
        ("soft", scene("jittered", 16, AREA, "")),
        ("lens", scene("random", 8, POINT, LENS)),
        ("regular_soft", scene("regular", 16, AREA, "")),
    ] {
        std::fs::write(dir.join(format!("scenes/{file}.json")), text).unwrap();
    }
    let g = snell(&[
        "fixtures",
        "generate",
        "--dir",
        s(&dir),
        "--spp",
        "256",
        "-q",
    ]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    dir
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
}

/// A check report without what differs between runs (times, provenance).
fn comparable(mut v: serde_json::Value) -> serde_json::Value {
    let o = v.as_object_mut().unwrap();
    o.remove("provenance");
    o.remove("duration_s");
    o.remove("shard");
    for r in o["rows"].as_array_mut().unwrap() {
        r.as_object_mut().unwrap().remove("time_s");
    }
    v
}

#[test]
fn each_fixture_is_checked_with_its_own_settings_exact_or_statistical() {
    let dir = fixtures("modes");
    let prov = json(&dir.join("ref/exact.json"));
    assert_eq!(prov["mode"], "exact");
    assert_eq!(
        (prov["replicas"].as_u64(), prov["spp"].as_u64()),
        (Some(1), Some(4))
    );
    let soft = json(&dir.join("ref/soft.json"));
    assert_eq!(soft["mode"], "statistical");
    assert_eq!(soft["sampler"], "jittered");
    assert_eq!(
        (soft["batch"].as_u64(), soft["replicas"].as_u64()),
        (Some(4), Some(16))
    );
    assert_eq!(
        json(&dir.join("ref/regular_soft.json"))["mode"],
        "statistical"
    );
    let out = dir.join("check.json");
    let c = snell(&[
        "fixtures",
        "check",
        "--dir",
        s(&dir),
        "-q",
        "--json",
        s(&out),
    ]);
    let text = String::from_utf8_lossy(&c.stdout);
    assert_eq!(c.status.code(), Some(0), "{text}");
    let v = json(&out);
    assert!(v["provenance"]["git_commit"].is_string());
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for r in rows {
        assert_eq!(r["status"], "PASS", "{r}");
    }
    assert_eq!(rows[0]["scene"], "exact");
    assert_eq!(rows[0]["exact_mismatches"], 0);

    // An exact fixture whose reference differs in one value fails, naming it.
    let exr = dir.join("ref/exact.exr");
    let scene = dir.join("scenes/exact.json");
    let dimmer = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("[40, 40, 40]", "[39.9, 40, 40]");
    std::fs::write(&scene, &dimmer).unwrap();
    let c = snell(&[
        "fixtures",
        "check",
        "--dir",
        s(&dir),
        "--only",
        "exact",
        "-q",
    ]);
    assert_eq!(c.status.code(), Some(1), "a changed scene is STALE");
    assert!(String::from_utf8_lossy(&c.stdout).contains("STALE"));
    let g = snell(&[
        "fixtures",
        "generate",
        "--dir",
        s(&dir),
        "--only",
        "exact",
        "-q",
    ]);
    assert!(g.status.success());
    std::fs::write(&scene, dimmer.replace("[39.9, 40, 40]", "[40, 40, 40]")).unwrap();
    // The scene is back, the reference is the dimmer light's: regenerate the hash of the
    // inputs only, so the check must find the difference in the pixels themselves.
    let p = dir.join("ref/exact.json");
    let mut pv = json(&p);
    let now = snell_check_inputs_hash(&scene);
    pv["inputs_sha256"] = now.into();
    std::fs::write(&p, serde_json::to_string_pretty(&pv).unwrap()).unwrap();
    let c = snell(&[
        "fixtures",
        "check",
        "--dir",
        s(&dir),
        "--only",
        "exact",
        "-q",
    ]);
    let text = String::from_utf8_lossy(&c.stdout);
    assert_eq!(c.status.code(), Some(1), "{text}");
    assert!(
        text.contains("FAIL") && text.contains("value(s) differ"),
        "{text}"
    );
    assert!(exr.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The inputs hash `fixtures generate` records for a scene without meshes.
fn snell_check_inputs_hash(scene: &Path) -> String {
    snell_check::fixtures::provenance::hashes(scene).unwrap().1
}

#[test]
fn a_reference_that_does_not_match_its_hash_is_an_error_even_if_it_decodes() {
    let dir = fixtures("hash");
    // Swap two valid references: both decode, neither is the one its provenance hashed.
    let (a, b) = (dir.join("ref/soft.exr"), dir.join("ref/regular_soft.exr"));
    let tmp = dir.join("swap.exr");
    std::fs::rename(&a, &tmp).unwrap();
    std::fs::rename(&b, &a).unwrap();
    std::fs::rename(&tmp, &b).unwrap();
    let c = snell(&["fixtures", "check", "--dir", s(&dir), "--allow-stale", "-q"]);
    let out = String::from_utf8_lossy(&c.stdout);
    assert_eq!(c.status.code(), Some(2), "{out}");
    assert!(
        out.contains("corrupt reference") && out.contains("soft.exr"),
        "{out}"
    );
    assert!(!out.contains("STALE"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merged_check_shards_equal_one_run_and_bad_sets_are_named() {
    let dir = fixtures("merge");
    let whole = dir.join("whole.json");
    let c = snell(&[
        "fixtures",
        "check",
        "--dir",
        s(&dir),
        "-q",
        "--json",
        s(&whole),
    ]);
    assert_eq!(c.status.code(), Some(0));
    let one = comparable(json(&whole));
    for n in [1u32, 2, 3] {
        let mut parts = Vec::new();
        for i in (1..=n).rev() {
            let p = dir.join(format!("part{i}of{n}.json"));
            let shard = format!("{i}/{n}");
            let c = snell(&[
                "fixtures",
                "check",
                "--dir",
                s(&dir),
                "-q",
                "--shard",
                &shard,
                "--json",
                s(&p),
            ]);
            assert_eq!(c.status.code(), Some(0));
            parts.push(p);
        }
        let merged = dir.join(format!("merged{n}.json"));
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(|p| s(p)));
        args.extend(["-o", s(&merged)]);
        let m = snell(&args);
        assert_eq!(
            m.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&m.stderr)
        );
        assert_eq!(comparable(json(&merged)), one, "{n} shards");
        if n > 1 {
            let m = snell(&[&args[..2], &args[n as usize + 1..]].concat());
            let e = String::from_utf8_lossy(&m.stderr);
            assert_eq!(m.status.code(), Some(2));
            assert!(
                e.contains(&format!("1/{n}")) && e.contains("missing"),
                "{e}"
            );
            let mut dup = args.clone();
            dup.insert(1, s(&parts[0]));
            let m = snell(&dup);
            let e = String::from_utf8_lossy(&m.stderr);
            assert_eq!(m.status.code(), Some(2));
            assert!(e.contains(&format!("shard {n}/{n} given twice")), "{e}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
