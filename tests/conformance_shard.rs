//! `snell conformance run|check --shard I/N` and `snell merge` of their parts, through the
//! binary: N merged shards report exactly what one run reports (every figure and verdict bit
//! for bit; only times and the command line differ) for several N, also for failing cases; a
//! missing or duplicated shard, a part of another export or renderer, and parts of different
//! commands are errors naming them (exit 2, nothing written).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snell-conf-shard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn snell(args: &[&str]) -> Output {
    Command::new(SNELL).args(args).output().expect("snell runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A report without what legitimately differs between runs: times and the command line.
fn comparable(mut v: serde_json::Value) -> serde_json::Value {
    let o = v.as_object_mut().unwrap();
    o.remove("duration_s");
    o["provenance"]
        .as_object_mut()
        .unwrap()
        .remove("command_line");
    for c in o["cases"].as_array_mut().unwrap() {
        c.as_object_mut().unwrap().remove("time_s");
    }
    v
}

/// A JUnit report without its times and command line.
fn comparable_xml(p: &Path) -> String {
    let text = std::fs::read_to_string(p).unwrap();
    let mut out = String::new();
    for line in text
        .lines()
        .filter(|l| !l.contains("name=\"command_line\""))
    {
        let mut rest = line;
        while let Some(i) = rest.find(" time=\"") {
            out.push_str(&rest[..i]);
            let after = &rest[i + 7..];
            rest = &after[after.find('"').unwrap() + 1..];
        }
        out.push_str(rest);
        out.push('\n');
    }
    out
}

/// `snell conformance CMD DIR ARGS… -q --json OUT --junit OUT.xml`: the exit code.
fn conformance(cmd: &str, dir: &Path, args: &[&str], out: &Path) -> Option<i32> {
    let xml = out.with_extension("xml");
    let mut a = vec!["conformance", cmd, s(dir)];
    a.extend_from_slice(args);
    a.extend(["--json", s(out), "--junit", s(&xml)]);
    if cmd == "run" {
        a.push("-q");
    }
    let o = snell(&a);
    assert_ne!(o.status.code(), Some(2), "{a:?}: {}", stderr(&o));
    o.status.code()
}

/// `snell merge PARTS… -o OUT --junit OUT.xml`.
fn merge(parts: &[PathBuf], out: &Path) -> Output {
    let xml = out.with_extension("xml");
    let mut a = vec!["merge"];
    a.extend(parts.iter().map(|p| s(p)));
    a.extend(["-o", s(out), "--junit", s(&xml)]);
    snell(&a)
}

/// Shard `whole`'s command as N parts (`cmd` with `args` and `--shard I/N`, given from the
/// last shard to the first), merge them, and compare with the whole run's reports.
fn parts_merge_to_whole(
    dir: &Path,
    cmd: &str,
    args: &[&str],
    whole: &Path,
    n: u32,
) -> Vec<PathBuf> {
    let code = json(whole)["summary"]["failed"]
        .as_u64()
        .map(|f| i32::from(f > 0));
    let mut parts = Vec::new();
    for i in (1..=n).rev() {
        let stem = whole.file_stem().unwrap().to_str().unwrap();
        let p = dir.join(format!("{stem}-{i}of{n}.json"));
        let shard = format!("{i}/{n}");
        let mut a = args.to_vec();
        a.extend(["--shard", &shard]);
        let c = conformance(cmd, dir, &a, &p);
        let part = json(&p);
        assert_eq!(part["provenance"]["shard"], shard.as_str());
        assert_eq!(part["conformance"]["shard"]["index"], i);
        // A shard exits as its own cases say; a failure anywhere shows in some shard.
        assert!(c == Some(0) || c == code, "{cmd} {shard}: exit {c:?}");
        parts.push(p);
    }
    let merged = dir.join(format!("merged-{cmd}-{n}.json"));
    let m = merge(&parts, &merged);
    assert_eq!(m.status.code(), code, "{n} shards: {}", stderr(&m));
    assert_eq!(
        comparable(json(&merged)),
        comparable(json(whole)),
        "{cmd}: {n} shards merged differ from one run"
    );
    assert_eq!(
        comparable_xml(&merged.with_extension("xml")),
        comparable_xml(&whole.with_extension("xml")),
        "{cmd}: {n} shards' JUnit"
    );
    parts
}

#[test]
fn merged_conformance_shards_equal_one_run_and_bad_sets_are_named() {
    let dir = tmp("merge");
    let out = snell(&["conformance", "export", s(&dir), "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let renders = dir.join("renders");
    let cases = json(&dir.join("manifest.json"))["cases"]
        .as_array()
        .unwrap()
        .len() as u32;

    // `run` whole, and as 2 shards rendering into their own directory.
    let whole_run = dir.join("run.json");
    assert_eq!(
        conformance("run", &dir, &["--renderer", "snell"], &whole_run),
        Some(0)
    );
    let r2 = dir.join("r2");
    let run_args = ["--renderer", "snell", "--renders", s(&r2)];
    let run_parts = parts_merge_to_whole(&dir, "run", &run_args, &whole_run, 2);
    // Each shard rendered only its own cases.
    let rendered = |d: &Path| walk(d).len();
    assert_eq!(rendered(&r2), rendered(&renders));

    // `check` of the same renders, whole and as 1, 3 and more shards than cases (empty parts).
    let whole_check = dir.join("check.json");
    let check_args = ["--renders", s(&renders)];
    assert_eq!(
        conformance("check", &dir, &check_args, &whole_check),
        Some(0)
    );
    let mut check3 = Vec::new();
    for n in [1, 3, cases + 2] {
        let p = parts_merge_to_whole(&dir, "check", &check_args, &whole_check, n);
        if n == 3 {
            check3 = p;
        }
    }

    // Failing cases merge the same: a mutant's renders, checked whole and as 2 shards.
    let bad = dir.join("bad");
    let mutant = ["--renderer", "snell", "--renders", s(&bad)];
    let whole_bad = dir.join("bad.json");
    let mut a = mutant.to_vec();
    a.extend(["--mutant", "beer-entering"]);
    assert_eq!(conformance("run", &dir, &a, &whole_bad), Some(1));
    assert_eq!(json(&whole_bad)["provenance"]["mutant"], "beer-entering");
    let bad_check = dir.join("bad-check.json");
    let bad_args = ["--renders", s(&bad)];
    assert_eq!(conformance("check", &dir, &bad_args, &bad_check), Some(1));
    parts_merge_to_whole(&dir, "check", &bad_args, &bad_check, 2);

    // A missing shard, a duplicated one: exit 2 naming it, nothing written.
    let out = dir.join("never.json");
    let m = merge(&check3[1..], &out);
    assert_eq!(m.status.code(), Some(2));
    assert!(stderr(&m).contains("shard 3/3 missing"), "{}", stderr(&m));
    let dup = [&check3[..], &check3[..1]].concat();
    let m = merge(&dup, &out);
    assert_eq!(m.status.code(), Some(2));
    assert!(
        stderr(&m).contains("shard 3/3 given twice"),
        "{}",
        stderr(&m)
    );
    // A shard of `run` with shards of `check`: rendered by someone else.
    let mixed = [&check3[..2], &run_parts[..1]].concat();
    let m = merge(&mixed, &out);
    assert_eq!(m.status.code(), Some(2));
    assert!(stderr(&m).contains("rendered by snell"), "{}", stderr(&m));
    // A part of another export (its manifest's hash differs).
    let other = dir.join("other.json");
    let mut v = json(&check3[0]);
    v["conformance"]["manifest_sha256"] = "0".repeat(64).into();
    std::fs::write(&other, v.to_string()).unwrap();
    let m = merge(&[check3[1].clone(), check3[2].clone(), other.clone()], &out);
    assert_eq!(m.status.code(), Some(2));
    let e = stderr(&m);
    assert!(
        e.contains("other.json") && e.contains("different export"),
        "{e}"
    );
    // A part whose cases are not its shard's.
    let mut v = json(&check3[0]);
    v["cases"].as_array_mut().unwrap().pop();
    std::fs::write(&other, v.to_string()).unwrap();
    let m = merge(&[check3[1].clone(), check3[2].clone(), other.clone()], &out);
    assert_eq!(m.status.code(), Some(2));
    assert!(stderr(&m).contains("not its shard's"), "{}", stderr(&m));
    // Parts of different commands: a fixtures check's report among conformance parts.
    let fixtures = dir.join("fixtures-part.json");
    std::fs::write(&fixtures, r#"{"rows": [], "scenes": []}"#).unwrap();
    let m = merge(&[check3[0].clone(), fixtures], &out);
    assert_eq!(m.status.code(), Some(2));
    let e = stderr(&m);
    assert!(
        e.contains("fixtures-part.json") && e.contains("do not merge"),
        "{e}"
    );
    assert!(!out.exists() && !out.with_extension("xml").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every file under `d`.
fn walk(d: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(d).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}
