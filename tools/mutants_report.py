"""The kill rate of a cargo-mutants sample, stage by stage (tools/cargo_mutants.sh, then
tools/mutants_validate.py), per module and in all, with a 95 % Clopper-Pearson interval.

Stages, each judging only what the ones before left alive: first snell-core's unit tests at
the commit cargo-mutants copied (its outcomes.json), then each RESULTS file of
tools/mutants_validate.py in the order given (default: validate.json, `snell validate` at that
commit, then unit.json and validate-again.json, a later commit's unit tests and validate, where
present).
A timeout, a crash and a failing build of an otherwise viable mutant count as caught (the
suite notices); cargo-mutants' `unviable` (does not compile) are left out.

usage: python3 tools/mutants_report.py OUTDIR [RESULTS...]
"""

from __future__ import annotations

import json
import math
import sys
from collections import defaultdict
from pathlib import Path

CAUGHT = {"caught", "crashed", "timeout", "unbuildable"}


def binom_cdf(k: int, n: int, p: float) -> float:
    return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k + 1))


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Exact binomial interval for k successes in n (bisection on the binomial CDF)."""
    a = (1 - level) / 2

    def solve(f, lo=0.0, hi=1.0):
        for _ in range(60):
            mid = (lo + hi) / 2
            if f(mid):
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2

    lower = 0.0 if k == 0 else solve(lambda p: 1 - binom_cdf(k - 1, n, p) < a)
    upper = 1.0 if k == n else solve(lambda p: binom_cdf(k, n, p) > a)
    return lower, upper


def module(name: str) -> str:
    path = name.split(":")[0].removeprefix("core/src/")
    return path.split("/")[0].removesuffix(".rs")


def load(path: Path) -> dict[str, str]:
    if not path.exists():
        return {}
    return {e["name"]: e["result"] for e in json.loads(path.read_text())}


def main() -> int:
    args = sys.argv[1:]
    if not args:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    out = Path(args[0])
    stage_files = args[1:] or [f for f in ("validate.json", "unit.json", "validate-again.json")
                               if (out / f).exists()]
    stages = [(f.removesuffix(".json"), load(out / f)) for f in stage_files]
    outcomes = json.loads((out / "mutants.out" / "outcomes.json").read_text())["outcomes"]
    rows = defaultdict(lambda: defaultdict(int))
    survivors = []
    for o in outcomes:
        if "Mutant" not in o["scenario"]:
            continue  # the baseline
        name = o["scenario"]["Mutant"]["name"]
        s = o["summary"]
        r = rows[module(name)]
        if s == "Unviable":
            r["unviable"] += 1
            continue
        if s in ("CaughtMutant", "Timeout"):
            r["lib tests"] += 1
            continue
        for i, (label, results) in enumerate(stages):
            v = results.get(name)
            if v is None and i == 0:
                r["pending"] += 1
                break
            if v in CAUGHT:
                r[label] += 1
                break
        else:
            r["missed"] += 1
            survivors.append(name)
    cols = ["lib tests"] + [label for label, _ in stages] + ["missed"]
    total = defaultdict(int)
    print("| module | viable | " + " | ".join(cols) + " | killed |")
    print("|---|---|" + "---|" * len(cols) + "---|")
    for m in sorted(rows):
        r = rows[m]
        viable = sum(r[c] for c in cols)
        for c in cols + ["unviable", "pending"]:
            total[c] += r[c]
        if viable:
            killed = viable - r["missed"]
            print(f"| {m} | {viable} | " + " | ".join(str(r[c]) for c in cols)
                  + f" | {100 * killed / viable:.0f} % |")
    viable = sum(total[c] for c in cols)
    if not viable:
        print("no judged mutants yet")
        return 0
    at_head = total["lib tests"] + (total[stages[0][0]] if stages else 0)
    now = viable - total["missed"]
    print(f"| all | {viable} | " + " | ".join(str(total[c]) for c in cols)
          + f" | {100 * now / viable:.0f} % |")
    print()
    for label, k in (("at the sampled commit (unit tests + the first stage)", at_head),
                     ("after every stage given", now)):
        lo, hi = clopper_pearson(k, viable)
        print(f"killed {label}: {k}/{viable} = {100 * k / viable:.1f} % "
              f"(95 % CI {100 * lo:.1f}–{100 * hi:.1f} %)")
    print(f"unviable {total['unviable']}, not yet judged by validate {total['pending']}")
    print()
    print("survivors:")
    for s in survivors:
        print("  " + s)
    return 0


if __name__ == "__main__":
    sys.exit(main())
