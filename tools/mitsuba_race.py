"""Peer race: snell against Mitsuba 3 (`scalar_rgb`), single thread, on two scenes.

- **soft_shadow**: a diffuse receiver plane, a parallelogram area light and a parallel
  parallelogram occluder, seen by an orthographic camera that looks straight down at the
  receiver from below the occluder (so the camera sees only the receiver and the exact penumbra
  oracle gives every pixel). Ground truth: `examples/penumbra_reference.rs`, i.e.
  `snell_oracle::penumbra` (Lambert's formula for the visible part of the light) box-filtered
  over each pixel. Mitsuba: `direct` integrator with one emitter sample and no BSDF sample per
  camera sample — the same estimator as snell's (docs/conventions.md: one shadow ray toward a point
  chosen uniformly on the light).
- **glass**: clear dielectric sphere and box (exact Fresnel, ior 1.5, in air of ior exactly
  1) in front of coloured rectangular area lights and a constant background, seen by a
  perspective camera. Only specular paths exist (no diffuse surface), so both engines estimate
  the same integral. Ground truth: a shared high-spp reference, the average of one snell and
  one Mitsuba render (each at REF_SPP); the script reports their difference against its noise,
  which tests that the two translations agree. Mitsuba: `path` integrator, `max_depth` = snell's
  `max_depth` + 1 (snell counts interactions, the camera ray being level 0; Mitsuba counts path
  segments, 1 = directly visible emitters), Russian roulette off (`rr_depth` above
  `max_depth`).

Conventions matched: box pixel filter (`rfilter box`, radius ½ pixel: each sample counts in its
own pixel only), linear RGB radiance in float EXR on both sides (no sRGB), the light's radiance
L as Mitsuba's `area` emitter radiance (one-sided, the side of snell's `a × b`), `fov_axis`
"y" for snell's vertical field of view, Mitsuba's default `ext_ior` (air, 1.000277) replaced by
exactly 1. Samplers: snell `jittered` against Mitsuba `stratified`, and snell `random` against
Mitsuba `independent` (not like for like: snell's `--sampler` sets the pixel pattern only, its
light dimensions stay jittered for square spp, where `independent` is independent everywhere);
snell's glass is raced with both dielectric splits (its default
deterministic split, which traces both rays, and the stochastic one, which picks one as
Mitsuba does).

Threads: snell runs with `--threads 1`; Mitsuba with `drjit.set_thread_count(1)` (its scalar
renderer runs blocks on Dr.Jit's thread pool); the CSV shows it: CPU time never exceeds wall time.
Time, two clocks: wall time — snell's own render time (`snell render` prints samples/s;
seconds = samples / rate, which leaves out process start and EXR writing) and Mitsuba's
`mi.render` call (scene loading left out likewise) — and CPU time (user + system) of the same
work: snell's child-process CPU time less its fixed overhead (`snell_overhead`), Mitsuba's
`time.process_time()` around `mi.render`. On a shared machine wall time includes waiting for a
core; CPU time does not, so it is the steadier figure. Each point is the run with the least
wall time of REPEATS. RMSE over all pixels and channels against the ground truth.

Equal-time error ratio: snell's RMSE / Mitsuba's RMSE at the same time, and equal-error time
ratio: snell's time / Mitsuba's time at the same RMSE, both by linear interpolation of
log RMSE against log time, evaluated over the time (RMSE) range both curves cover and reported
as the geometric mean over that range (with its min and max). < 1 means snell is better.

Writes benchmarks/mitsuba_race.csv, benchmarks/mitsuba_race.svg and prints the ratios.
Not part of CI (Mitsuba is a 40 MB wheel and the race takes minutes):

    python3 -m venv target/venv-peers
    target/venv-peers/bin/pip install -r tools/requirements.txt -r tools/requirements-peers.txt
    cargo build --release --example penumbra_reference
    target/venv-peers/bin/python tools/mitsuba_race.py target/release/snell

usage: python tools/mitsuba_race.py path/to/snell [--quick]
"""

from __future__ import annotations

import copy
import csv
import json
import math
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks"

# spp sweep: perfect squares (both stratified samplers need them), ×4 per step, from noise
# dominated to well converged.
SPPS = [1, 4, 16, 64, 256, 1024]
# Shared glass reference: 4× the largest sweep spp per engine, so its variance (averaged over
# two renders: 1/8 of the top sweep point's) inflates the top point's RMSE by ≈ 6 %; the
# reference's own noise, estimated from the two renders' difference, is also subtracted.
REF_SPP = 4096
# Best of this many timed runs per point.
REPEATS = 2
# Subpixels per axis of the oracle's midpoint rule (its error is printed and is far below the
# lowest RMSE measured).
ORACLE_SUBPIXELS = 16

SOFT_SHADOW = {
    "render": {"width": 96, "height": 96, "spp": 16, "sampler": "jittered", "seed": 0,
               "max_depth": 0},
    # Straight down from below the occluder (y = 1.0 < 1.2): only the receiver is in view.
    "camera": {"projection": "orthographic", "eye": [0.1, 1.0, 0.05], "look_at": [0.1, 0.0, 0.05],
               "up": [0, 0, -1], "height": 3.6},
    "background": [0, 0, 0],
    "materials": {"floor": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
                  "block": {"type": "diffuse", "albedo": [0.7, 0.3, 0.2]}},
    # a × b points down (−y): the light emits toward the receiver.
    "lights": [{"type": "parallelogram", "corner": [-0.75, 3, -0.75], "edge_a": [1.5, 0, 0],
                "edge_b": [0, 0, 1.5], "radiance": [4, 4, 4]}],
    "objects": [
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
        # A sheared, rotated parallelogram in the plane y = 1.2, parallel to the light.
        {"type": "parallelogram", "corner": [-0.45, 1.2, -0.55], "edge_a": [0.9, 0, 0.25],
         "edge_b": [-0.2, 0, 0.95], "material": "block"},
    ],
}

GLASS = {
    "render": {"width": 96, "height": 72, "spp": 16, "sampler": "jittered", "seed": 0,
               "max_depth": 6},
    "camera": {"projection": "perspective", "eye": [0, 1.2, 5], "look_at": [0, 0.8, 0],
               "up": [0, 1, 0], "vfov": 40},
    "background": [0.3, 0.35, 0.45],
    "materials": {
        "clear": {"type": "dielectric", "ior": 1.5, "fresnel": "exact"},
    },
    # Emitters on a back wall (z = −3) facing the camera (+z), and a warm one overhead facing
    # down; a ray can never reach their unlit backs.
    "lights": [
        {"type": "parallelogram", "corner": [-3, -0.5, -3], "edge_a": [2.5, 0, 0],
         "edge_b": [0, 1.2, 0], "radiance": [2.0, 0.4, 0.3]},
        {"type": "parallelogram", "corner": [-0.4, -0.5, -3], "edge_a": [1.2, 0, 0],
         "edge_b": [0, 3.5, 0], "radiance": [0.3, 1.6, 0.5]},
        {"type": "parallelogram", "corner": [1.0, 0.9, -3], "edge_a": [2.2, 0, 0],
         "edge_b": [0, 1.4, 0], "radiance": [0.4, 0.6, 2.5]},
        {"type": "parallelogram", "corner": [-2, 4, -2], "edge_a": [0, 0, 3],
         "edge_b": [4, 0, 0], "radiance": [1.5, 1.3, 1.0]},
    ],
    "objects": [
        {"type": "sphere", "center": [-0.8, 0.8, 0.3], "radius": 0.75, "material": "clear"},
        {"type": "box", "min": [0.3, 0.1, -0.4], "max": [1.5, 1.5, 0.4], "material": "clear"},
    ],
}


# --------------------------------------------------------------------------------------------
# Mitsuba translation


def _rectangle_to_world(corner, a, b):
    """Mitsuba's `rectangle` is [−1, 1]² in z = 0 with normal +z: map it onto snell's
    parallelogram `corner + ξ1 a + ξ2 b` (local x → a/2, y → b/2, z → unit a × b)."""
    import mitsuba as mi
    c, a, b = (np.asarray(v, float) for v in (corner, a, b))
    n = np.cross(a, b)
    n /= np.linalg.norm(n)
    centre = c + 0.5 * (a + b)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = 0.5 * a, 0.5 * b, n, centre
    return mi.ScalarTransform4f(m.tolist())


def _rgb(v):
    return {"type": "rgb", "value": [float(x) for x in v]}


def mitsuba_scene(desc: dict, sampler: str) -> dict:
    """The Mitsuba scene dictionary for one of this file's snell scenes."""
    import mitsuba as mi
    T = mi.ScalarTransform4f
    r, cam = desc["render"], desc["camera"]
    film = {"type": "hdrfilm", "width": r["width"], "height": r["height"],
            "pixel_format": "rgb", "component_format": "float32", "rfilter": {"type": "box"}}
    smp = {"type": sampler, "sample_count": r["spp"]}
    to_world = T().look_at(origin=cam["eye"], target=cam["look_at"], up=cam["up"])
    if cam["projection"] == "orthographic":
        # Mitsuba's orthographic sensor spans x ∈ [−1, 1] (and y by the aspect ratio) before
        # to_world; snell spans ±(W/H)·height/2 horizontally.
        s = r["width"] / r["height"] * cam["height"] / 2
        sensor = {"type": "orthographic", "to_world": to_world @ T().scale([s, s, 1]),
                  "near_clip": 1e-3, "film": film, "sampler": smp}
    else:
        sensor = {"type": "perspective", "fov_axis": "y", "fov": cam["vfov"],
                  "to_world": to_world, "film": film, "sampler": smp}
    scene = {"type": "scene", "sensor": sensor}
    depth = r["max_depth"]
    if desc is SOFT_SHADOW or any(o["type"] == "plane" for o in desc["objects"]):
        scene["integrator"] = {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0}
    else:
        scene["integrator"] = {"type": "path", "max_depth": depth + 1, "rr_depth": depth + 2}
    if any(desc["background"]):
        scene["background"] = {"type": "constant", "radiance": _rgb(desc["background"])}
    bsdfs = {}
    for name, m in desc["materials"].items():
        if m["type"] == "diffuse":
            bsdfs[name] = {"type": "diffuse", "reflectance": _rgb(m["albedo"])}
        elif m["type"] == "dielectric":
            assert m.get("fresnel") == "exact" and "attenuation" not in m, \
                "Mitsuba's dielectric is exact Fresnel without Beer absorption"
            bsdfs[name] = {"type": "dielectric", "int_ior": m["ior"], "ext_ior": 1.0}
    for i, l in enumerate(desc["lights"]):
        assert l["type"] == "parallelogram" and not l.get("two_sided"), l
        scene[f"light{i}"] = {"type": "rectangle",
                              "to_world": _rectangle_to_world(l["corner"], l["edge_a"],
                                                              l["edge_b"]),
                              "emitter": {"type": "area", "radiance": _rgb(l["radiance"])}}
    for i, o in enumerate(desc["objects"]):
        bsdf = bsdfs[o["material"]]
        if o["type"] == "plane":
            # A 200 × 200 square stands in for the infinite plane (the view sees ±2).
            p, n = np.asarray(o["point"], float), np.asarray(o["normal"], float)
            assert np.allclose(n, [0, 1, 0]), "only a y-up receiver is translated"
            shape = {"type": "rectangle",
                     "to_world": _rectangle_to_world(p + [-100, 0, 100], [200, 0, 0],
                                                     [0, 0, -200])}
        elif o["type"] == "parallelogram":
            shape = {"type": "rectangle",
                     "to_world": _rectangle_to_world(o["corner"], o["edge_a"], o["edge_b"])}
        elif o["type"] == "sphere":
            shape = {"type": "sphere", "center": o["center"], "radius": o["radius"]}
        elif o["type"] == "box":
            lo, hi = np.asarray(o["min"], float), np.asarray(o["max"], float)
            shape = {"type": "cube", "to_world": T().translate(((lo + hi) / 2).tolist())
                     @ T().scale(((hi - lo) / 2).tolist())}
        else:
            raise ValueError(f"no Mitsuba translation for {o['type']}")
        shape["bsdf"] = bsdf
        scene[f"shape{i}"] = shape
    return scene


class Mitsuba:
    """Mitsuba 3, scalar_rgb, one thread."""

    def __init__(self):
        import drjit as dr
        import mitsuba as mi
        mi.set_variant("scalar_rgb")
        dr.set_thread_count(1)
        mi.set_log_level(mi.LogLevel.Warn)
        self.mi, self.version = mi, mi.__version__

    def render(self, desc: dict, sampler: str, spp: int, seed: int) -> tuple[np.ndarray, float, float]:
        """(image, wall seconds, CPU seconds) of `mi.render` (scene loading not timed)."""
        d = copy.deepcopy(desc)
        d["render"]["spp"] = spp
        scene = self.mi.load_dict(mitsuba_scene(d, sampler))
        w0, c0 = time.perf_counter(), time.process_time()
        img = self.mi.render(scene, spp=spp, seed=seed)
        arr = np.array(img, dtype=np.float64)
        return arr, time.perf_counter() - w0, time.process_time() - c0


# --------------------------------------------------------------------------------------------
# snell


def read_rgb(path: Path) -> np.ndarray:
    """R, G, B of an EXR (by channel name), H × W × 3, f64."""
    buf = oiio.ImageBuf(str(path))
    names = list(buf.spec().channelnames)
    px = buf.get_pixels(oiio.FLOAT)
    return np.stack([px[:, :, names.index(c)] for c in "RGB"], -1).astype(np.float64)


def snell_overhead(exe: str, desc: dict, tmp: Path) -> float:
    """CPU seconds of a `snell render` that does no rendering work to speak of (the scene at
    1 × 1 pixel, 1 spp): process start, scene loading and EXR writing, which `mi.render`'s
    timing leaves out on Mitsuba's side. Best of 5."""
    d = copy.deepcopy(desc)
    d["render"]["width"] = d["render"]["height"] = 1
    return min(snell_render(exe, d, tmp, "random", 1, 0)[2] for _ in range(5))


def snell_render(exe: str, desc: dict, tmp: Path, sampler: str, spp: int, seed: int,
                 split: str | None = None) -> tuple[np.ndarray, float, float]:
    """(image, render seconds from snell's samples/s, child CPU seconds)."""
    d = copy.deepcopy(desc)
    if split:
        for m in d["materials"].values():
            if m["type"] == "dielectric":
                m["split"] = split
    scene = tmp / "scene.json"
    scene.write_text(json.dumps(d))
    out = tmp / "out.exr"
    import resource
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([exe, "render", scene, "-o", out, "--spp", str(spp), "--sampler",
                        sampler, "--seed", str(seed), "--threads", "1"],
                       capture_output=True, text=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    m = re.search(r"([\d.]+) s, ([\d.]+) M samples/s", p.stdout)
    r = d["render"]
    rate = float(m.group(2)) * 1e6
    # The rate has 3 significant digits where the printed seconds have 2 decimals; a tiny
    # render prints a rate of 0.00, and then the seconds are all there is.
    seconds = r["width"] * r["height"] * spp / rate if rate > 0 else float(m.group(1))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return read_rgb(out), seconds, cpu


# --------------------------------------------------------------------------------------------
# Ratios


def interp_loglog(xs, ys, x):
    """log y at log x by linear interpolation of a curve given by (xs, ys), x inside."""
    lx, ly = np.log(xs), np.log(ys)
    order = np.argsort(lx)
    return float(np.exp(np.interp(math.log(x), lx[order], ly[order])))


def ratios(snell_pts, mitsuba_pts):
    """Equal-time RMSE ratio and equal-RMSE time ratio (snell / Mitsuba) over the shared range:
    (geometric mean, min, max) of each, sampled at 32 log-spaced points."""
    st, se = np.array([p[0] for p in snell_pts]), np.array([p[1] for p in snell_pts])
    mt, me = np.array([p[0] for p in mitsuba_pts]), np.array([p[1] for p in mitsuba_pts])
    out = {}
    t0, t1 = max(st.min(), mt.min()), min(st.max(), mt.max())
    if t0 < t1:
        ts = np.exp(np.linspace(math.log(t0), math.log(t1), 32))
        r = [interp_loglog(st, se, t) / interp_loglog(mt, me, t) for t in ts]
        out["equal_time_error"] = (float(np.exp(np.mean(np.log(r)))), min(r), max(r))
    # RMSE decreases with time: interpolate time as a function of RMSE.
    e0, e1 = max(se.min(), me.min()), min(se.max(), me.max())
    if e0 < e1:
        es = np.exp(np.linspace(math.log(e0), math.log(e1), 32))
        r = [interp_loglog(se, st, e) / interp_loglog(me, mt, e) for e in es]
        out["equal_error_time"] = (float(np.exp(np.mean(np.log(r)))), min(r), max(r))
    return out


def rmse(img: np.ndarray, truth: np.ndarray, truth_var: float = 0.0) -> float:
    """RMSE over pixels and channels, with the truth's own mean variance subtracted."""
    return math.sqrt(max(float(np.mean((img - truth) ** 2)) - truth_var, 0.0))


# --------------------------------------------------------------------------------------------
# Plot


def plot(rows, path: Path) -> None:
    """One log–log panel per scene: RMSE against seconds, one polyline per engine/variant."""
    scenes = sorted({r["scene"] for r in rows}, reverse=True)
    W, H, PAD = 420.0, 300.0, 50.0
    colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * len(scenes)}" '
           f'height="{H + 110}" font-family="sans-serif" font-size="11">',
           f'<rect width="100%" height="100%" fill="white"/>']
    for p, scene in enumerate(scenes):
        pts = [r for r in rows if r["scene"] == scene and r["rmse"] > 0]
        lx = [math.log10(r["seconds"]) for r in pts]
        ly = [math.log10(r["rmse"]) for r in pts]
        x0, x1, y0, y1 = min(lx), max(lx), min(ly), max(ly)
        sx = lambda x: p * W + PAD + (x - x0) / (x1 - x0) * (W - 1.5 * PAD)  # noqa: E731
        sy = lambda y: 25 + (y1 - y) / (y1 - y0) * (H - PAD)  # noqa: E731
        svg.append(f'<text x="{p * W + PAD}" y="15" font-weight="bold">{scene}: RMSE vs '
                   f'seconds (log-log, 1 thread)</text>')
        svg.append(f'<rect x="{p * W + PAD}" y="25" width="{W - 1.5 * PAD}" height="{H - PAD}"'
                   f' fill="none" stroke="#888"/>')
        for k in range(math.floor(x0), math.ceil(x1) + 1):
            if x0 <= k <= x1:
                svg.append(f'<text x="{sx(k):.1f}" y="{H - 10}" text-anchor="middle">1e{k} s'
                           f'</text>')
        for k in range(math.floor(y0), math.ceil(y1) + 1):
            if y0 <= k <= y1:
                svg.append(f'<text x="{p * W + 5}" y="{sy(k):.1f}">1e{k}</text>')
        variants = list(dict.fromkeys(f"{r['engine']} {r['variant']}" for r in pts))
        for i, v in enumerate(variants):
            vp = [r for r in pts if f"{r['engine']} {r['variant']}" == v]
            c = colors[i % len(colors)]
            dash = ' stroke-dasharray="5,3"' if v.startswith("mitsuba") else ""
            line = " ".join(f"{sx(math.log10(r['seconds'])):.1f},{sy(math.log10(r['rmse'])):.1f}"
                            for r in vp)
            svg.append(f'<polyline points="{line}" fill="none" stroke="{c}" stroke-width="1.6"'
                       f'{dash}/>')
            for r in vp:
                svg.append(f'<circle cx="{sx(math.log10(r["seconds"])):.1f}" '
                           f'cy="{sy(math.log10(r["rmse"])):.1f}" r="2.2" fill="{c}"/>')
            svg.append(f'<text x="{p * W + PAD + 10}" y="{H + 12 + 14 * i}" fill="{c}">{v}</text>')
    svg.append("</svg>")
    path.write_text("\n".join(svg) + "\n")


# --------------------------------------------------------------------------------------------


def main() -> int:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    if len(args) != 1:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    exe = args[0]
    spps = SPPS[:4] if quick else SPPS
    ref_spp = 256 if quick else REF_SPP
    example = Path(exe).parent / "examples" / "penumbra_reference"
    mts = Mitsuba()
    rows = []
    summary = {}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        # Ground truth for the soft shadow: the Rust oracle.
        scene = tmp / "soft_shadow.json"
        scene.write_text(json.dumps(SOFT_SHADOW))
        p = subprocess.run([example, scene, tmp / "truth.exr", str(ORACLE_SUBPIXELS)],
                           capture_output=True, text=True, check=True)
        print("oracle:", p.stdout.strip())
        truths = {"soft_shadow": (read_rgb(tmp / "truth.exr"), 0.0)}
        # Shared glass reference: one snell and one Mitsuba render at ref_spp, averaged.
        g_s, _, _ = snell_render(exe, GLASS, tmp, "jittered", ref_spp, 7)
        g_m, _, _ = mts.render(GLASS, "stratified", ref_spp, 7)
        half_diff = 0.5 * (g_s - g_m)
        # Var(mean of two) = E[(a − b)²]/4 when both are unbiased estimates of one image.
        truths["glass"] = (0.5 * (g_s + g_m), float(np.mean(half_diff ** 2)))
        summary["glass_reference"] = {
            "snell_minus_mitsuba_mean": float(np.mean(g_s - g_m)),
            "stderr_of_that_mean": float(np.std(g_s - g_m) / math.sqrt(g_s.size)),
            "relative": float(np.mean(g_s - g_m) / np.mean(0.5 * (g_s + g_m))),
        }
        print("glass reference: mean(snell − Mitsuba) = "
              f"{summary['glass_reference']['snell_minus_mitsuba_mean']:+.3e} ± "
              f"{summary['glass_reference']['stderr_of_that_mean']:.1e} "
              f"({100 * summary['glass_reference']['relative']:+.3f} %)")
        races = {
            "soft_shadow": (SOFT_SHADOW, [("jittered", "stratified", None),
                                          ("random", "independent", None)]),
            "glass": (GLASS, [("jittered", "stratified", None),
                              ("jittered", "stratified", "stochastic"),
                              ("random", "independent", None)]),
        }
        for name, (desc, pairs) in races.items():
            truth, tvar = truths[name]
            overhead = snell_overhead(exe, desc, tmp)
            summary[f"{name}_snell_cpu_overhead_s"] = overhead
            print(f"{name}: snell's fixed CPU overhead {overhead:.4f} s (subtracted)")
            done_mitsuba = set()
            for s_sampler, m_sampler, split in pairs:
                s_variant = s_sampler + (f", {split} split" if split else "")
                jobs = [("snell", s_variant)]
                if m_sampler not in done_mitsuba:
                    jobs.append(("mitsuba", m_sampler))
                    done_mitsuba.add(m_sampler)
                for engine, variant in jobs:
                    for spp in spps:
                        best = None
                        for rep in range(REPEATS):
                            if engine == "snell":
                                img, secs, cpu = snell_render(exe, desc, tmp, s_sampler, spp,
                                                              1 + rep, split)
                                cpu = max(cpu - overhead, 1e-4)
                            else:
                                img, secs, cpu = mts.render(desc, m_sampler, spp, 1 + rep)
                            e = rmse(img, truth, tvar)
                            if best is None or secs < best["seconds"]:
                                best = {"scene": name, "engine": engine, "variant": variant,
                                        "spp": spp, "seconds": secs, "cpu_seconds": cpu,
                                        "rmse": e}
                        rows.append(best)
                        print(f"{name:12} {engine:8} {variant:26} {spp:5} spp "
                              f"{best['seconds']:9.4f} s (cpu {best['cpu_seconds']:8.4f}) "
                              f"RMSE {best['rmse']:.4e}", flush=True)
    # Ratios: each snell variant against the Mitsuba sampler it was paired with.
    print()
    for name, (desc, pairs) in races.items():
        for s_sampler, m_sampler, split in pairs:
            s_variant = s_sampler + (f", {split} split" if split else "")
            key = f"{name}: snell {s_variant} / mitsuba {m_sampler}"
            summary[key] = {}
            for clock in ("seconds", "cpu_seconds"):
                sp = [(r[clock], r["rmse"]) for r in rows if r["scene"] == name
                      and r["engine"] == "snell" and r["variant"] == s_variant]
                mp = [(r[clock], r["rmse"]) for r in rows if r["scene"] == name
                      and r["engine"] == "mitsuba" and r["variant"] == m_sampler]
                rr = ratios(sp, mp)
                summary[key][clock] = rr
                parts = [f"{k.replace('_', ' ')} {v[0]:.3f} (range {v[1]:.3f}..{v[2]:.3f})"
                         for k, v in rr.items()]
                print(f"{key} [{clock}]: " + "; ".join(parts))
    OUT.mkdir(exist_ok=True)
    suffix = "_quick" if quick else ""
    with open(OUT / f"mitsuba_race{suffix}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    summary["mitsuba_version"] = mts.version
    summary["spps"] = spps
    summary["ref_spp"] = ref_spp
    (OUT / f"mitsuba_race{suffix}.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(rows, OUT / f"mitsuba_race{suffix}.svg")
    print(f"wrote benchmarks/mitsuba_race{suffix}.csv, .json and .svg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
