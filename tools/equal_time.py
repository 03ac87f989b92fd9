"""Equal-time and equal-error comparisons of run-time/error curves (log–log interpolation).

Used by tools/mitsuba_race.py, and on its own to read `snell bench error`'s CSV:

    python3 tools/equal_time.py benchmarks/error.csv

For each scene, every variant is compared with the scene's baseline variant (BASELINE):
the equal-time RMSE ratio variant/baseline (< 1: the variant is more accurate for the same
time) and the equal-RMSE time ratio (< 1: the variant is faster to the same accuracy), as the
geometric mean over the range both curves cover, with the range's min and max; and, where the
two curves cross, the time of the crossing. Standard library only.
"""

from __future__ import annotations

import csv
import math
import sys
from collections import defaultdict

# The reference strategy of `snell bench error` for every scene: the jittered distribution
# estimator (the fixtures' own sampler).
BASELINE = "jittered"
# Points sampled, log-evenly, over a shared range.
SAMPLES = 32


def interp_loglog(xs, ys, x: float) -> float:
    """y at x on the curve (xs, ys), linear in log x / log y; x clamped to the curve's range."""
    pts = sorted(zip(map(math.log, xs), map(math.log, ys)))
    lx = math.log(x)
    if lx <= pts[0][0]:
        return math.exp(pts[0][1])
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if lx <= x1:
            f = (lx - x0) / (x1 - x0) if x1 > x0 else 0.0
            return math.exp(y0 + f * (y1 - y0))
    return math.exp(pts[-1][1])


def _logspace(a: float, b: float, n: int = SAMPLES) -> list[float]:
    return [math.exp(math.log(a) + (math.log(b) - math.log(a)) * i / (n - 1)) for i in range(n)]


def _summary(r: list[float]) -> tuple[float, float, float]:
    return (math.exp(sum(map(math.log, r)) / len(r)), min(r), max(r))


def ratios(test: list[tuple[float, float]], base: list[tuple[float, float]]) -> dict:
    """Compare two (seconds, rmse) curves: {"equal_time_error": (geomean, min, max),
    "equal_error_time": (...), "crossings_s": [...]} for test / base, over the shared range.
    Equal-error time uses only strictly decreasing parts of a curve (a biased estimator's
    plateau has no inverse)."""
    st, se = zip(*test)
    bt, be = zip(*base)
    out: dict = {}
    t0, t1 = max(min(st), min(bt)), min(max(st), max(bt))
    if t0 < t1:
        ts = _logspace(t0, t1)
        r = [interp_loglog(st, se, t) / interp_loglog(bt, be, t) for t in ts]
        out["equal_time_error"] = _summary(r)
        out["crossings_s"] = [math.sqrt(a * b) for a, b, ra, rb in
                              zip(ts, ts[1:], r, r[1:]) if (ra - 1) * (rb - 1) < 0]

    def decreasing(t, e):
        pts = sorted(zip(t, e))
        keep = [pts[0]]
        for p in pts[1:]:
            if p[1] < keep[-1][1] * 0.98:  # a 2 % drop per step at least: not a plateau
                keep.append(p)
        return [p[0] for p in keep], [p[1] for p in keep]

    st2, se2 = decreasing(st, se)
    bt2, be2 = decreasing(bt, be)
    if len(st2) > 1 and len(bt2) > 1:
        e0, e1 = max(min(se2), min(be2)), min(max(se2), max(be2))
        if e0 < e1:
            es = _logspace(e0, e1)
            r = [interp_loglog(se2, st2, e) / interp_loglog(be2, bt2, e) for e in es]
            out["equal_error_time"] = _summary(r)
    return out


def main() -> int:
    if len(sys.argv) != 2:
        print("usage: python3 tools/equal_time.py benchmarks/error.csv", file=sys.stderr)
        return 2
    curves: dict = defaultdict(lambda: defaultdict(list))
    with open(sys.argv[1]) as f:
        for row in csv.DictReader(f):
            if float(row["rmse"]) > 0:
                curves[row["scene"]][row["variant"]].append(
                    (float(row["seconds"]), float(row["rmse"])))
    print(f"{'scene':12} {'variant vs ' + BASELINE:38} {'equal-time RMSE ratio':>30} "
          f"{'equal-RMSE time ratio':>30}  crossing")
    for scene, variants in curves.items():
        for name, pts in variants.items():
            if name == BASELINE:
                continue
            r = ratios(pts, variants[BASELINE])
            cell = lambda k: (f"{r[k][0]:.3f} ({r[k][1]:.2f}..{r[k][2]:.2f})"  # noqa: E731
                              if k in r else "-")
            cross = ", ".join(f"{c * 1e3:.1f} ms" for c in r.get("crossings_s", [])) or "-"
            print(f"{scene:12} {name:38} {cell('equal_time_error'):>30} "
                  f"{cell('equal_error_time'):>30}  {cross}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
