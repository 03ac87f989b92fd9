#!/usr/bin/env python3
"""Check snell's JUnit XML reports with an independent parser (junitparser, pinned in
tools/requirements.txt), as CI systems read them.

    junit_check.py REPORT.xml --tests N [--failures F | --some-failures] [--property KEY=VALUE ...]

Asserts the file parses, the suite holds N testcases (and F failures, default 0; at least one
with --some-failures, as under an injected mutant), each failure
carries a message naming the statistic, p and α, and every given property is recorded.
Exit 0 when all hold, 1 otherwise."""

import argparse
import sys

from junitparser import Failure, JUnitXml


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("--tests", type=int, required=True)
    ap.add_argument("--failures", type=int, default=0)
    ap.add_argument("--some-failures", action="store_true")
    ap.add_argument("--property", action="append", default=[])
    a = ap.parse_args()
    xml = JUnitXml.fromfile(a.report)
    suites = list(xml)
    problems = []
    if len(suites) != 1:
        problems.append(f"{len(suites)} testsuites, expected 1")
    suite = suites[0]
    cases = list(suite)
    failed = [c for c in cases if any(isinstance(r, Failure) for r in c.result)]
    if len(cases) != a.tests or suite.tests != a.tests:
        problems.append(f"{len(cases)} testcases (tests={suite.tests}), expected {a.tests}")
    if a.some_failures:
        if not failed or suite.failures != len(failed):
            problems.append(f"{len(failed)} failures (failures={suite.failures}), expected some")
    elif len(failed) != a.failures or suite.failures != a.failures:
        problems.append(f"{len(failed)} failures (failures={suite.failures}), expected {a.failures}")
    for c in failed:
        msg = " ".join(r.message or "" for r in c.result)
        for word in ("statistic", " p ", "α"):
            if word not in msg:
                problems.append(f"{c.name}: failure message {msg!r} lacks {word.strip()!r}")
    props = {p.name: p.value for p in suite.properties()}
    for kv in a.property:
        k, v = kv.split("=", 1)
        if props.get(k) != v:
            problems.append(f"property {k} is {props.get(k)!r}, expected {v!r}")
    for k in ("snell_version", "git_commit", "command_line", "threads", "host"):
        if not props.get(k):
            problems.append(f"property {k} missing")
    for p in problems:
        print(f"junit_check: {a.report}: {p}", file=sys.stderr)
    if not problems:
        print(f"junit_check: {a.report}: {len(cases)} testcases, {len(failed)} failures, provenance recorded")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
