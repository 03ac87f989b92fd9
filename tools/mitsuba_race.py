"""Peer race: snell against Mitsuba 3 (`scalar_rgb` and the vectorised JIT `llvm_ad_rgb`), on
one thread and on all, on three scenes (benchmarks/scenes/race_*.json, which `snell bench render`
also renders).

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
  the same integral. Mitsuba: `path` integrator, `max_depth` = snell's `max_depth` + 1 (snell
  counts interactions, the camera ray being level 0; Mitsuba counts path segments, 1 = directly
  visible emitters), Russian roulette off (`rr_depth` above `max_depth`).
- **mesh**: the 81 920-triangle icosphere (fixtures/meshes/icosphere.obj, flat-shaded: Mitsuba
  `face_normals`), diffuse, casting a soft shadow on a diffuse parallelogram ground under a
  parallelogram light; Mitsuba `direct` as for soft_shadow, so both estimate the same integral.
- Ground truth of glass and mesh: a shared high-spp reference, the average of one snell and one
  Mitsuba `scalar_rgb` render (each at REF_SPP); the script reports their difference against its
  noise, which tests that the two translations agree, and subtracts the reference's own noise.

Conventions matched: box pixel filter (`rfilter box`, radius ½ pixel: each sample counts in its
own pixel only), linear RGB radiance in float EXR on both sides (no sRGB), the light's radiance
L as Mitsuba's `area` emitter radiance (one-sided, the side of snell's `a × b`), `fov_axis`
"y" for snell's vertical field of view, Mitsuba's default `ext_ior` (air, 1.000277) replaced by
exactly 1. Samplers: snell `jittered` against Mitsuba `stratified` (snell's light dimensions are
jittered too). snell's glass is raced with both dielectric splits (its default deterministic
split, which traces both rays, and the stochastic one, which picks one as Mitsuba does).
Batches: snell's default `render.batch` splits a pixel's samples into independent stratified
batches (the largest square leaving 16 batches, 2×2 at least from 16 spp up: 1024 spp is 16
batches of 8×8) so that its variance channel is honest, which gives up some of the
stratification; Mitsuba's `stratified` sampler stratifies all of a pixel's
samples and estimates no variance. Every scene is raced both ways: snell's default, and
`"batch" = spp` ("one batch": one stratified set per pixel, Mitsuba's design).

Threads: `--threads 1` / `drjit.set_thread_count(1)`, and all cores on both sides. Time, two
clocks: wall time — snell's own rendering time (`snell render` prints the rendering's
samples/s apart from the whole; seconds = samples / rate, which leaves out process start,
scene loading, and encoding and writing the EXR: until 2026-12-18 the printed rate included
the EXR's ZIP compression and sync, about 2.5 ms a 96 × 96 render) and Mitsuba's `mi.render`
call (scene loading left out likewise) — and CPU time (user + system, summed over threads) of
the same work: snell's child-process CPU time less its fixed overhead (`snell_overhead`, which
does not take off the EXR encoding of the full-size image),
Mitsuba's `time.process_time()` around `mi.render`. `llvm_ad_rgb` compiles its kernels on first
use: each point is rendered once untimed first (both engines, to warm caches alike), and the
JIT's compile time of every timed run (Dr.Jit's kernel history: code generation + LLVM backend)
is reported apart and taken off its wall time, not charged. Each point is timed REPEATS times.

Equal-time error ratio: snell's RMSE / Mitsuba's RMSE at the same time, and equal-error time
ratio: snell's time / Mitsuba's time at the same RMSE, both by linear interpolation of
log RMSE against log time, evaluated over the time (RMSE) range both curves cover and reported
as the geometric mean over that range. The headline figure uses each point's fastest run; the
spread is the range of the same ratio computed from the i-th run of every point, i = 1..REPEATS.
< 1 means snell is better.

libLLVM: Dr.Jit's LLVM backend loads a shared libLLVM at run time; `llvm_ad_rgb` needs version
≥ 16. The script takes DRJIT_LIBLLVM_PATH if set, else the newest libLLVM it finds under /usr/lib,
prints which, and skips `llvm_ad_rgb` (saying how to get one: Debian 12 has `libllvm16` and
`libllvm19`, `apt-get install libllvm19`) if the newest is older than 16.

Writes benchmarks/mitsuba_race.csv, .json and .svg and prints the table of ratios. Not part of
CI (Mitsuba is a 40 MB wheel and the race takes long):

    python3 -m venv target/venv-peers
    target/venv-peers/bin/pip install -r tools/requirements.txt -r tools/requirements-peers.txt
    cargo build --release --example penumbra_reference
    target/venv-peers/bin/python tools/mitsuba_race.py target/release/snell

`--quick` (1–16 spp, reference 64 spp, 2 runs, the scenes at a quarter of their pixels) checks the
script in a few minutes; its figures mean nothing. `--threads N` sets "all" (default: every
core); `--scene NAME` (repeatable: soft_shadow, glass, mesh) races only those scenes.

usage: python tools/mitsuba_race.py path/to/snell [--quick] [--threads N] [--scene NAME]...
"""

from __future__ import annotations

import copy
import csv
import glob
import json
import math
import os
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
# Shared reference: 4× the largest sweep spp per engine, so its variance (averaged over two
# renders: 1/8 of the top sweep point's) inflates the top point's RMSE by ≈ 6 %; the
# reference's own noise, estimated from the two renders' difference, is also subtracted.
REF_SPP = 4096
# Timed runs per point (after one untimed warm-up run).
REPEATS = 3
# Subpixels per axis of the oracle's midpoint rule (its error is printed and is far below the
# lowest RMSE measured).
ORACLE_SUBPIXELS = 16
# Mitsuba variants raced, and the least libLLVM version the JIT one needs.
VARIANTS = ["scalar_rgb", "llvm_ad_rgb"]
MIN_LLVM = 16

SCENES_DIR = ROOT / "benchmarks" / "scenes"
# name → (scene file, ground truth, [(snell sampler, Mitsuba sampler, snell options)]); the
# options are `SPLIT` (the dielectric split "stochastic") and `ONE_BATCH` ("batch" = spp).
SPLIT, ONE_BATCH = "stochastic split", "one batch"
RACES = {
    "soft_shadow": ("race_soft_shadow.json", "oracle", [("jittered", "stratified", ()),
                                                          ("jittered", "stratified", (ONE_BATCH,))]),
    "glass": ("race_glass.json", "shared", [("jittered", "stratified", ()),
                                             ("jittered", "stratified", (ONE_BATCH,)),
                                             ("jittered", "stratified", (SPLIT,)),
                                             ("jittered", "stratified", (SPLIT, ONE_BATCH))]),
    "mesh": ("race_mesh.json", "shared", [("jittered", "stratified", ()),
                                           ("jittered", "stratified", (ONE_BATCH,))]),
}


def snell_label(sampler: str, options: tuple) -> str:
    """The row label of a snell variant: its sampler and options."""
    return ", ".join((sampler,) + tuple(options))


def load_scene(file: str) -> dict:
    """A race scene, its mesh paths made absolute (the scene is rewritten elsewhere)."""
    path = SCENES_DIR / file
    desc = json.loads(path.read_text())
    for o in desc["objects"]:
        if "obj" in o:
            o["obj"] = str((path.parent / o["obj"]).resolve())
    return desc


def cpu_description() -> dict:
    """The CPU the race ran on: its model and the widest vector instruction set it has. Dr.Jit's
    LLVM backend compiles for the host, so `llvm_ad_rgb` works 16 lanes at a time on an AVX-512
    CPU and 8 on an AVX2 one, while snell's code is the same on both: ratios measured on
    machines of different widths are not comparable."""
    model, flags = "unknown", set()
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                key, _, value = line.partition(":")
                if key.strip() == "model name" and model == "unknown":
                    model = value.strip()
                elif key.strip() == "flags" and not flags:
                    flags = set(value.split())
    except OSError:
        pass
    widths = (("avx512f", "AVX-512"), ("avx2", "AVX2"), ("sse2", "SSE2"))
    isa = next((name for flag, name in widths if flag in flags), "unknown")
    return {"model": model, "vector_isa": isa}


def find_libllvm() -> tuple[str | None, int]:
    """(path, major version) of the libLLVM Dr.Jit will load: DRJIT_LIBLLVM_PATH, else the
    newest shared libLLVM under /usr/lib or target/llvm (tools/fetch_libllvm.sh); (None, 0) if
    there is none."""
    def major(p: str) -> int:
        m = (re.search(r"libLLVM(?:-|\.so\.)(\d+)", os.path.basename(p))
             or re.search(r"llvm-(\d+)", p))
        return int(m.group(1)) if m else 0
    env = os.environ.get("DRJIT_LIBLLVM_PATH")
    if env:
        return env, major(env)
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "target", "llvm", "root",
                        "usr", "lib", "*", "libLLVM*.so*")
    found = (glob.glob("/usr/lib/llvm-*/lib/libLLVM*.so*") + glob.glob("/usr/lib/*/libLLVM*.so*")
             + glob.glob(here))
    found = [p for p in found if major(p) > 0]
    if not found:
        return None, 0
    best = max(found, key=lambda p: (major(p), -len(p)))
    return best, major(best)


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
    if any(m["type"] == "diffuse" for m in desc["materials"].values()):
        # Direct light only on diffuse surfaces, as snell's diffuse material.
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
        elif o["type"] == "mesh":
            shape = {"type": "obj", "filename": o["obj"], "face_normals": True}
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
    """Mitsuba 3 in one of VARIANTS, at a given thread count."""

    def __init__(self):
        import drjit as dr
        import mitsuba as mi
        self.dr, self.mi, self.version = dr, mi, mi.__version__

    def render(self, variant: str, desc: dict, sampler: str, spp: int, seed: int,
               threads: int) -> tuple[np.ndarray, float, float, float]:
        """(image, wall seconds, CPU seconds, JIT compile seconds) of `mi.render` (scene loading
        not timed). Wall seconds are less the compile time, which is reported apart."""
        dr, mi = self.dr, self.mi
        mi.set_variant(variant)
        mi.set_log_level(mi.LogLevel.Warn)
        dr.set_thread_count(threads)
        d = copy.deepcopy(desc)
        d["render"]["spp"] = spp
        scene = mi.load_dict(mitsuba_scene(d, sampler))
        jit = variant.startswith("llvm")
        if jit:
            dr.set_flag(dr.JitFlag.KernelHistory, True)
            dr.kernel_history()  # clears it
        w0, c0 = time.perf_counter(), time.process_time()
        img = mi.render(scene, spp=spp, seed=seed)
        arr = np.array(img, dtype=np.float64)  # waits for the kernels
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        compile_s = 0.0
        if jit:
            for k in dr.kernel_history():
                compile_s += (k.get("codegen_time", 0.0) + k.get("backend_time", 0.0)) / 1e3
        return arr, wall - compile_s, cpu, compile_s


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
    return min(snell_render(exe, d, tmp, "random", 1, 0, 1)[2] for _ in range(5))


def snell_render(exe: str, desc: dict, tmp: Path, sampler: str, spp: int, seed: int,
                 threads: int, options: tuple = ()) -> tuple[np.ndarray, float, float]:
    """(image, render seconds from snell's samples/s, child CPU seconds)."""
    d = copy.deepcopy(desc)
    if SPLIT in options:
        for m in d["materials"].values():
            if m["type"] == "dielectric":
                m["split"] = "stochastic"
    d["render"]["spp"] = spp  # the file's own spp must agree with its batch
    if ONE_BATCH in options:
        d["render"]["batch"] = spp
    scene = tmp / "scene.json"
    scene.write_text(json.dumps(d))
    out = tmp / "out.exr"
    import resource
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([exe, "render", scene, "-o", out, "--spp", str(spp), "--sampler",
                        sampler, "--seed", str(seed), "--threads", str(threads), "--quiet"],
                       capture_output=True, text=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    # `… T s; rendering U s, R M samples/s`: U and R time the rendering alone, without
    # encoding and writing the EXR (T has them), as `mi.render` is timed on Mitsuba's side.
    m = re.search(r"rendering ([\d.]+) s, ([\d.]+) M samples/s", p.stdout)
    if m is None:
        raise SystemExit(f"mitsuba_race: unexpected `snell render` summary: {p.stdout!r}")
    r = d["render"]
    rate = float(m.group(2)) * 1e6
    # The rate has 3 significant digits where the printed seconds have 4 decimals; a tiny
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
    """One log–log panel per scene and thread count: RMSE against wall seconds, one polyline per
    engine/variant (each point's fastest run)."""
    panels = list(dict.fromkeys((r["scene"], r["threads"]) for r in rows))
    W, H, PAD = 420.0, 300.0, 50.0
    colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * len(panels)}" '
           f'height="{H + 110}" font-family="sans-serif" font-size="11">',
           '<rect width="100%" height="100%" fill="white"/>']
    for p, (scene, threads) in enumerate(panels):
        pts = [r for r in rows if (r["scene"], r["threads"]) == (scene, threads)
               and r["rmse"] > 0 and r["seconds"] > 0]
        if not pts:
            continue
        lx = [math.log10(r["seconds"]) for r in pts]
        ly = [math.log10(r["rmse"]) for r in pts]
        x0, x1, y0, y1 = min(lx), max(lx), min(ly), max(ly)
        sx = lambda x: p * W + PAD + (x - x0) / max(x1 - x0, 1e-9) * (W - 1.5 * PAD)  # noqa: E731
        sy = lambda y: 25 + (y1 - y) / max(y1 - y0, 1e-9) * (H - PAD)  # noqa: E731
        svg.append(f'<text x="{p * W + PAD}" y="15" font-weight="bold">{scene}: RMSE vs '
                   f'seconds (log-log, {threads} thread{"s" if threads > 1 else ""})</text>')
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


def quarter(desc: dict) -> dict:
    """The scene at half its width and height (for --quick)."""
    d = copy.deepcopy(desc)
    d["render"]["width"] //= 2
    d["render"]["height"] //= 2
    return d


def shared_reference(exe, mts, desc, tmp, ref_spp, threads):
    """(truth, its mean variance, translation check): the average of a snell and a Mitsuba
    scalar_rgb render at ref_spp."""
    g_s, _, _ = snell_render(exe, desc, tmp, "jittered", ref_spp, 7, threads)
    g_m, _, _, _ = mts.render("scalar_rgb", desc, "stratified", ref_spp, 7, threads)
    half_diff = 0.5 * (g_s - g_m)
    check = {
        "snell_minus_mitsuba_mean": float(np.mean(g_s - g_m)),
        "stderr_of_that_mean": float(np.std(g_s - g_m) / math.sqrt(g_s.size)),
        "relative": float(np.mean(g_s - g_m) / np.mean(0.5 * (g_s + g_m))),
    }
    # Var(mean of two) = E[(a − b)²]/4 when both are unbiased estimates of one image.
    return 0.5 * (g_s + g_m), float(np.mean(half_diff ** 2)), check


def ratio_with_spread(points, s_key, m_key, clock):
    """{ratio name: (value from the fastest runs, min over runs i, max over runs i)}."""
    best_s = [(min(p[clock]), p["rmse_runs"][p[clock].index(min(p[clock]))]) for p in points[s_key]]
    best_m = [(min(p[clock]), p["rmse_runs"][p[clock].index(min(p[clock]))]) for p in points[m_key]]
    head = ratios(best_s, best_m)
    runs = len(points[s_key][0][clock])
    per_run = [ratios([(p[clock][i], p["rmse_runs"][i]) for p in points[s_key]],
                      [(p[clock][i], p["rmse_runs"][i]) for p in points[m_key]])
               for i in range(runs)]
    out = {}
    for k, v in head.items():
        vals = [r[k][0] for r in per_run if k in r]
        out[k] = (v[0], min(vals), max(vals))
    return out


def main() -> int:
    argv = sys.argv[1:]
    quick = "--quick" in argv
    all_threads = os.cpu_count() or 1
    if "--threads" in argv:
        i = argv.index("--threads")
        all_threads = int(argv[i + 1])
        del argv[i:i + 2]
    only = []
    while "--scene" in argv:
        i = argv.index("--scene")
        only.append(argv[i + 1])
        del argv[i:i + 2]
    races = {k: v for k, v in RACES.items() if not only or k in only}
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 1 or all_threads < 1 or not races or set(only) - set(RACES):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    exe = args[0]
    spps = SPPS[:3] if quick else SPPS
    ref_spp = 64 if quick else REF_SPP
    repeats = 2 if quick else REPEATS
    thread_counts = sorted({1, all_threads})
    example = Path(exe).parent / "examples" / "penumbra_reference"
    llvm_path, llvm_major = find_libllvm()
    variants = list(VARIANTS)
    if llvm_path and llvm_major >= MIN_LLVM:
        os.environ["DRJIT_LIBLLVM_PATH"] = llvm_path
        print(f"libLLVM: {llvm_path} (version {llvm_major})")
    else:
        print(f"libLLVM: {llvm_path or 'none found'} (version {llvm_major or '?'}): llvm_ad_rgb "
              f"needs ≥ {MIN_LLVM} and is skipped. On Debian 12: apt-get install libllvm19 (or "
              "bash tools/fetch_libllvm.sh), or point DRJIT_LIBLLVM_PATH at a libLLVM.so ≥ 16 (19 on a "
              "CPU without AVX-512).")
        variants.remove("llvm_ad_rgb")
    mts = Mitsuba()
    machine = cpu_description()
    print(f"CPU: {machine['model']}, widest vectors {machine['vector_isa']}")
    print(f"Mitsuba {mts.version}, variants {', '.join(variants)}; threads {thread_counts}; "
          f"spp {spps}; {repeats} timed runs a point")
    rows = []
    summary = {"cpu": machine, "mitsuba_version": mts.version, "libllvm": llvm_path,
               "libllvm_version": llvm_major, "variants": variants, "threads": thread_counts,
               "spps": spps, "ref_spp": ref_spp, "repeats": repeats, "reference_checks": {},
               "ratios": []}
    points = {}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for name, (file, truth_kind, pairs) in races.items():
            desc = load_scene(file)
            if quick:
                desc = quarter(desc)
            if truth_kind == "oracle":
                scene = tmp / f"{name}.json"
                scene.write_text(json.dumps(desc))
                p = subprocess.run([example, scene, tmp / "truth.exr", str(ORACLE_SUBPIXELS)],
                                   capture_output=True, text=True, check=True)
                print(f"{name} oracle:", p.stdout.strip())
                truth, tvar = read_rgb(tmp / "truth.exr"), 0.0
            else:
                truth, tvar, check = shared_reference(exe, mts, desc, tmp, ref_spp, all_threads)
                summary["reference_checks"][name] = check
                print(f"{name} reference: mean(snell − Mitsuba) = "
                      f"{check['snell_minus_mitsuba_mean']:+.3e} ± "
                      f"{check['stderr_of_that_mean']:.1e} ({100 * check['relative']:+.3f} %)")
            overhead = snell_overhead(exe, desc, tmp)
            summary[f"{name}_snell_cpu_overhead_s"] = overhead
            print(f"{name}: snell's fixed CPU overhead {overhead:.4f} s (subtracted)")
            for threads in thread_counts:
                jobs = []
                for s_sampler, _, options in pairs:
                    jobs.append(("snell", snell_label(s_sampler, options), s_sampler, options))
                for m_sampler in dict.fromkeys(m for _, m, _ in pairs):
                    for v in variants:
                        jobs.append(("mitsuba", f"{v} {m_sampler}", (v, m_sampler), None))
                for engine, label, how, options in jobs:
                    key = (name, threads, engine, label)
                    points[key] = []
                    for spp in spps:
                        runs = []
                        for rep in range(repeats + 1):
                            if engine == "snell":
                                img, secs, cpu = snell_render(exe, desc, tmp, how, spp, rep,
                                                              threads, options)
                                cpu, jit = max(cpu - overhead, 1e-4), 0.0
                            else:
                                img, secs, cpu, jit = mts.render(how[0], desc, how[1], spp, rep,
                                                                 threads)
                            if rep > 0:  # run 0 warms up (and compiles the JIT's kernels)
                                runs.append((secs, cpu, jit, rmse(img, truth, tvar)))
                        best = min(range(repeats), key=lambda i: runs[i][0])
                        row = {"scene": name, "threads": threads, "engine": engine,
                               "variant": label, "spp": spp, "seconds": runs[best][0],
                               "seconds_max": max(r[0] for r in runs),
                               "cpu_seconds": runs[best][1],
                               "jit_compile_seconds": max(r[2] for r in runs),
                               "rmse": runs[best][3]}
                        rows.append(row)
                        points[key].append({"seconds": [r[0] for r in runs],
                                            "cpu_seconds": [r[1] for r in runs],
                                            "rmse_runs": [r[3] for r in runs]})
                        jit_note = (f" + JIT {row['jit_compile_seconds']:.3f} s"
                                    if engine == "mitsuba" and label.startswith("llvm") else "")
                        print(f"{name:12} {threads:2} thr {engine:8} {label:26} {spp:5} spp "
                              f"{row['seconds']:9.4f} s..{row['seconds_max']:.4f}{jit_note} "
                              f"(cpu {row['cpu_seconds']:8.4f}) RMSE {row['rmse']:.4e}",
                              flush=True)
    # Ratios: each snell variant against each Mitsuba variant of the sampler it was paired with.
    table = []
    for name, (_, _, pairs) in races.items():
        for threads in thread_counts:
            for s_sampler, m_sampler, options in pairs:
                s_label = snell_label(s_sampler, options)
                for v in variants:
                    m_label = f"{v} {m_sampler}"
                    entry = {"scene": name, "threads": threads, "snell": s_label, "mitsuba": m_label}
                    for clock in ("seconds", "cpu_seconds"):
                        entry[clock] = ratio_with_spread(points, (name, threads, "snell", s_label),
                                                         (name, threads, "mitsuba", m_label), clock)
                    entry["jit_compile_seconds_max"] = max(
                        r["jit_compile_seconds"] for r in rows if r["scene"] == name
                        and r["threads"] == threads and r["variant"] == m_label)
                    table.append(entry)
    summary["ratios"] = table
    print()
    print("snell ÷ Mitsuba (< 1: snell better); value from each point's fastest run, "
          "[min..max] over runs")
    print(f"{'scene':12} {'thr':>3} {'snell':24} {'mitsuba':24} {'clock':5} "
          f"{'equal-time error':>24} {'equal-error time':>24} {'JIT s':>7}")
    for e in table:
        for clock, short in (("seconds", "wall"), ("cpu_seconds", "cpu")):
            cells = []
            for k in ("equal_time_error", "equal_error_time"):
                v = e[clock].get(k)
                cells.append(f"{v[0]:.3f} [{v[1]:.3f}..{v[2]:.3f}]" if v else "(no overlap)")
            print(f"{e['scene']:12} {e['threads']:3} {e['snell']:24} {e['mitsuba']:24} {short:5} "
                  f"{cells[0]:>24} {cells[1]:>24} {e['jit_compile_seconds_max']:7.3f}")
    OUT.mkdir(exist_ok=True)
    suffix = "_quick" if quick else ""
    with open(OUT / f"mitsuba_race{suffix}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    (OUT / f"mitsuba_race{suffix}.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(rows, OUT / f"mitsuba_race{suffix}.svg")
    print(f"wrote benchmarks/mitsuba_race{suffix}.csv, .json and .svg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
