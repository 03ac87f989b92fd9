"""Second stage of the cargo-mutants run: ask `snell validate` about each mutant the unit tests
missed (or, with `--check unit`, re-ask the unit tests of a later commit).

`tools/cargo_mutants.sh` tests every mutant of snell-core against the library's unit tests
only (fast builds at opt-level 0). The tracer's estimators are checked by `snell validate`,
which needs an optimised build, so each survivor is applied here to a second checkout of the
same commit, built in release, and run through the quick profile on one thread:

- `caught` — validate exits 1 (some case fails); the failing cases and their areas are kept;
- `crashed` — validate exits otherwise (a panic or an abort: a detected failure too);
- `timeout` — validate runs past TIMEOUT_S (the quick profile takes about a minute here);
- `missed` — validate passes: the survivor is listed in docs/validation.md#cargo-mutants with
  why no case sees it;
- `unbuildable` — the release build fails (the unit-test build did not).

The checkout is restored (`git checkout -- .`) after each mutant. Results go to
OUTDIR/validate.json, one entry per mutant, written atomically after each, so a stopped run
resumes where it stopped. `--follow` keeps polling OUTDIR while cargo-mutants is still adding
survivors, and ends when its outcomes file says the run has finished.

Tests added after a run are asked about its survivors with `--from RESULTS --check unit|validate`:
the mutants RESULTS (an earlier stage's JSON) lists as missed are applied to a checkout of the
newer commit (`patch` finds functions that moved) and judged by `cargo test -p snell-core
--all-features --lib` (`unit`, results in OUTDIR/unit.json) or by validate again
(OUTDIR/validate-again.json; `--results NAME` names another file, for a third commit's tests).
A diff that no longer applies is `unapplied`.

usage: python3 tools/mutants_validate.py OUTDIR CHECKOUT [--follow] [--target-dir DIR]
                                         [--from RESULTS --check unit|validate [--results NAME]]
  OUTDIR    cargo-mutants' output directory (the one holding mutants.out/)
  CHECKOUT  a clean git checkout (worktree) of the commit cargo-mutants copied (or, with
            --from, of the commit whose tests are asked)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Quick validate takes about 60 s on one thread here; ten times that is a hang, not a slow run.
TIMEOUT_S = 600
POLL_S = 20


def survivors(out: Path) -> tuple[list[dict], bool]:
    """The mutants cargo-mutants has reported missed so far, and whether its run has ended."""
    path = out / "mutants.out" / "outcomes.json"
    if not path.exists():
        return [], False
    try:
        d = json.loads(path.read_text())
    except json.JSONDecodeError:  # caught mid-write
        return [], False
    missed = [o for o in d["outcomes"] if o["summary"] == "MissedMutant"]
    return missed, d.get("end_time") is not None


def write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def judge(name: str, diff: Path, checkout: Path, target: Path, check: str) -> dict:
    entry = {"name": name, "diff": str(diff)}
    # Incremental: a mutant changes one function of snell-core, and its dependents (the checking
    # crate and the CLI) then rebuild in a fraction of a full release build.
    env = dict(os.environ, CARGO_TARGET_DIR=str(target), CARGO_INCREMENTAL="1")
    t0 = time.time()
    try:
        if subprocess.run(["patch", "-p0", "--forward", "--silent", "--no-backup-if-mismatch", "-i", str(diff)],
                          cwd=checkout, capture_output=True).returncode != 0:
            entry["result"] = "unapplied"
            return entry
        if check == "unit":
            u = subprocess.run(["cargo", "test", "--profile", "mutants", "-p", "snell-core",
                                "--all-features", "--lib"], cwd=checkout, env=env,
                               capture_output=True, text=True, timeout=TIMEOUT_S)
            entry["test_s"] = round(time.time() - t0, 1)
            failed = [line.split()[1] for line in u.stdout.splitlines()
                      if line.startswith("test ") and line.endswith("FAILED")]
            if u.returncode == 0:
                entry["result"] = "missed"
            elif failed or "test result: FAILED" in u.stdout:
                entry["result"] = "caught"
                entry["failed"] = failed
            else:
                entry["result"] = "unbuildable"
                entry["detail"] = u.stderr[-2000:]
            return entry
        b = subprocess.run(["cargo", "build", "--release", "--bin", "snell", "--quiet"],
                           cwd=checkout, env=env, capture_output=True, text=True)
        entry["build_s"] = round(time.time() - t0, 1)
        if b.returncode != 0:
            entry["result"] = "unbuildable"
            entry["detail"] = b.stderr[-2000:]
            return entry
        report = checkout / "mutant-validate.json"
        t1 = time.time()
        try:
            v = subprocess.run([str(target / "release" / "snell"), "validate", "--threads", "1",
                                "--quiet", "--json", str(report)], cwd=checkout,
                               capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            entry["result"] = "timeout"
            return entry
        entry["validate_s"] = round(time.time() - t1, 1)
        entry["exit"] = v.returncode
        if v.returncode == 0:
            entry["result"] = "missed"
        elif v.returncode == 1 and report.exists():
            cases = json.loads(report.read_text())["cases"]
            failed = [c for c in cases if not c["pass"]]
            entry["result"] = "caught"
            entry["failed"] = [c["id"] for c in failed]
            entry["areas"] = sorted({c["area"] for c in failed})
        else:
            entry["result"] = "crashed"
            entry["detail"] = v.stderr[-2000:]
        report.unlink(missing_ok=True)
        return entry
    finally:
        subprocess.run(["git", "checkout", "--", "."], cwd=checkout, check=True)


def main() -> int:
    argv = sys.argv[1:]
    usage = "usage:" + __doc__.split("usage:")[1].split("\n  OUTDIR")[0]
    follow = "--follow" in argv
    argv = [a for a in argv if a != "--follow"]
    opts = {"--target-dir": None, "--from": None, "--check": "validate", "--results": None}
    for flag in opts:
        if flag in argv:
            i = argv.index(flag)
            if i + 1 >= len(argv):
                print(usage, file=sys.stderr)
                return 2
            opts[flag] = argv[i + 1]
            del argv[i:i + 2]
    check = opts["--check"]
    source = Path(opts["--from"]).resolve() if opts["--from"] else None
    if len(argv) != 2 or check not in ("unit", "validate") or (source is None and check != "validate"):
        print(usage, file=sys.stderr)
        return 2
    out, checkout = Path(argv[0]).resolve(), Path(argv[1]).resolve()
    target = Path(opts["--target-dir"]).resolve() if opts["--target-dir"] else None
    target = target or checkout / "target"
    if subprocess.run(["git", "diff", "--quiet"], cwd=checkout).returncode != 0:
        print(f"{checkout}: the checkout has changes; it must be clean", file=sys.stderr)
        return 2
    results_path = out / (opts["--results"] or ("validate.json" if source is None else
                          "unit.json" if check == "unit" else "validate-again.json"))
    results = json.loads(results_path.read_text()) if results_path.exists() else []
    done = {r["name"] for r in results}
    while True:
        if source is None:
            missed, finished = survivors(out)
            todo = [(o["scenario"]["Mutant"]["name"], out / "mutants.out" / o["diff_path"])
                    for o in missed]
        else:
            earlier = json.loads(source.read_text())
            todo = [(e["name"], Path(e["diff"])) for e in earlier if e["result"] == "missed"]
            finished = True
        todo = [(n, d) for n, d in todo if n not in done]
        for name, diff in todo:
            entry = judge(name, diff, checkout, target, check)
            results.append(entry)
            done.add(entry["name"])
            write_atomic(results_path, json.dumps(results, indent=1))
            where = ", ".join(entry.get("failed", [])[:3])
            print(f"[{len(results)}] {entry['result']:11} {entry['name']}"
                  f"{'  ← ' + where if where else ''}", flush=True)
        if not follow or finished:
            break
        if not todo:
            time.sleep(POLL_S)
    counts = {}
    for r in results:
        counts[r["result"]] = counts.get(r["result"], 0) + 1
    print("mutants_validate:", ", ".join(f"{v} {k}" for k, v in sorted(counts.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
