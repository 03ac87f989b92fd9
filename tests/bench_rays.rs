//! `snell bench rays`: the table and its JSON on the default mesh set, and the errors (status 2)
//! of bad meshes, conflicting options and an output naming the input, before any work.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `snell bench rays ARGS --json JSON`, run to its end.
fn bench_rays(args: &[&str], json: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["bench", "rays"])
        .args(args)
        .arg("--json")
        .arg(json)
        .output()
        .unwrap()
}

/// A path of this process's own in the temporary directory.
fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("snell-bench-rays-{}-{name}", std::process::id()))
}

#[test]
fn default_set_reports_both_kinds_and_queries_as_table_and_json() {
    let json = tmp("rays.json");
    let o = bench_rays(&["--rays", "1024", "--repeat", "2"], &json);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.starts_with("mesh fixtures/meshes/icosphere.obj (81920 triangles)"));
    assert_eq!(
        table.lines().filter(|l| l.contains(" 1024 ")).count(),
        16,
        "{table}"
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("BVH build"));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["tool"], "snell bench rays");
    assert_eq!(v["meshes"][0]["triangles"], 81920);
    let rows = v["rows"].as_array().unwrap();
    let got: Vec<String> = rows
        .iter()
        .map(|r| {
            let (k, q, o, p) = (&r["rays"], &r["query"], &r["order"], &r["packet"]);
            format!("{k} {q} {o} {p}").replace('"', "")
        })
        .collect();
    let mut want = Vec::new();
    for kind in ["coherent", "incoherent"] {
        for query in ["nearest", "any-hit"] {
            for (order, packet) in [("input", 1), ("coherent", 1), ("input", 8), ("coherent", 8)] {
                want.push(format!("{kind} {query} {order} {packet}"));
            }
        }
    }
    assert_eq!(got, want);
    for r in rows {
        assert_eq!(
            (r["count"].as_u64(), r["repeat"].as_u64()),
            (Some(1024), Some(2))
        );
        let (best, worst) = (r["best_mrays"].as_f64(), r["worst_mrays"].as_f64());
        assert!(best >= worst && worst > Some(0.0), "{r}");
        let hit = r["hit_fraction"].as_f64().unwrap();
        assert!(hit > 0.0 && hit <= 1.0, "{r}");
    }
    // Nearest-hit and any-hit agree on which rays hit, in either order, with or without
    // packets.
    for kind in [0, 8] {
        let h = &rows[kind]["hit_fraction"];
        assert!(
            (kind..kind + 8).all(|i| &rows[i]["hit_fraction"] == h),
            "{rows:?}"
        );
    }
}

#[test]
fn bad_meshes_conflicts_and_an_input_as_output_exit_2_before_any_work() {
    let json = tmp("never.json");
    for args in [
        vec!["--mesh", "fixtures/meshes/does-not-exist.obj"],
        vec!["--mesh", "fixtures/scenes/spheres.json"],
        vec!["--mesh", "fixtures/meshes/icosphere.obj", "--set", "full"],
        vec!["--set", "everything"],
        vec!["--rays", "0"],
        vec!["--rays", "4194305"],
    ] {
        let o = bench_rays(&[&["--quiet"], &args[..]].concat(), &json);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty() && o.stdout.is_empty(), "{args:?}");
        assert!(!json.exists(), "{args:?} wrote the report");
    }
    let fixture = "fixtures/meshes/icosphere.obj";
    let before = std::fs::read(fixture).unwrap();
    let o = bench_rays(&["--set", "default"], Path::new(fixture));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("refusing to overwrite an input"));
    assert_eq!(std::fs::read(fixture).unwrap(), before);
}
