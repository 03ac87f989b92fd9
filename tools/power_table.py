#!/usr/bin/env python3
"""The power table of docs/validation.md: the smallest uniform bias each area's cases detect at
the suite's α, computed from one `snell validate --json` report (no extra renders).

    power_table.py QUICK.json [FULL.json] [--power 0.5]

A uniform bias scales every radiance by (1 − ε), so it moves a case's expected estimate by
ε·|oracle|. A two-sided z-type test at level α (the case's `alpha`) then rejects with
probability `power` once

    ε·|oracle| / stderr ≥ z_{1−α/2} + z_{power}        (z_{0.5} = 0: detected half the time)

so the detection threshold of one case is ε* = (z_{1−α/2} + z_{power})·stderr/|oracle|. It
applies to the tests whose statistic is (estimate − oracle)/stderr: `z`, `pooled_z` and
`per_pixel_t` (for the last, the stderr and oracle of the worst point, with the normal quantile
in place of Student's, so it is slightly optimistic at few replicates). Deterministic
(tolerance) cases see any error above their tolerance and are not listed; binomial, slope and
bias-shown cases are not radiance scales and are left out.

Per area the table shows the smallest ε* (the case that sees a uniform loss first) and that
case. Standard library only."""

import argparse
import json
import math
import sys
from statistics import NormalDist

Z_TESTS = {"z", "pooled_z", "per_pixel_t"}


def thresholds(path, power):
    with open(path) as f:
        report = json.load(f)
    z_power = NormalDist().inv_cdf(power) if power != 0.5 else 0.0
    best = {}
    for c in report["cases"]:
        if c["test"] not in Z_TESTS or c["alpha"] <= 0:
            continue
        o, se = abs(c["oracle"]), c["stderr"]
        if not (o > 0 and se > 0 and math.isfinite(se)):
            continue
        z = NormalDist().inv_cdf(1 - c["alpha"] / 2) + z_power
        eps = z * se / o
        area = c["area"]
        if area not in best or eps < best[area][0]:
            best[area] = (eps, c["id"])
    return report["profile"], best


def main():
    ap = argparse.ArgumentParser(description="power table from validate --json reports")
    ap.add_argument("reports", nargs="+")
    ap.add_argument("--power", type=float, default=0.5)
    a = ap.parse_args()
    power, args = a.power, a.reports
    tables = [thresholds(p, power) for p in args]
    areas = sorted({a for _, t in tables for a in t})
    head = " | ".join(f"{prof}: smallest ε (case)" for prof, _ in tables)
    print(f"| area | {head} |")
    print("|---|" + "---|" * len(tables))
    for a in areas:
        cells = []
        for _, t in tables:
            if a in t:
                eps, cid = t[a]
                cells.append(f"{100 * eps:.2f} % (`{cid}`)")
            else:
                cells.append("—")
        print(f"| {a} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
