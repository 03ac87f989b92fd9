"""Cross-check snell's image I/O, `snell diff` and FLIP against OpenImageIO and NVIDIA's FLIP.

Three independent implementations look at the same files:

1. **Read-back.** OpenImageIO reads every kind of file snell writes (EXR with and without
   variance channels, sRGB PNG, the `snell diff --map` error map, the EXR references in
   fixtures/ref): channel names, size and sample type must be what snell writes, and the values
   must be the ones snell itself reads:
   - the mean over R, G, B must equal `snell diff X X --json`'s `mean_ref`;
   - OpenImageIO writes back what it read, and `snell diff X COPY` must find max |diff| = 0;
   - variance channels: a TEST image `R,G,B + c·sqrt(variance)` (as OpenImageIO read them) is
     diffed against X; snell's chi²/dof, max |z| (the raw `max_z_raw`: snell tests the normal
     equivalent of its Student t on the file's `snell:varianceDof`) and per-channel pooled z,
     computed from *its* reading of the variance, must equal the same figures computed here
     from OpenImageIO's reading.
2. **idiff.** `snell diff --verdict classic` and OpenImageIO's `idiff` agree on the verdict
   (PASS / WARN / FAIL), the number of failing pixels, and the mean, RMS and max error, for
   image pairs that are identical, a noisy re-render, biased (light 3 % brighter) and shifted
   (camera moved about one pixel), under several threshold sets. EXR pairs only: for PNG, snell
   compares linear values where idiff compares the encoded bytes (documented in the README).
3. **FLIP.** On the same pairs, snell's FLIP mean is compared with `oiiotool --flipdiff`,
   `ImageBufAlgo.FLIP_diff` and the `flip-evaluator` package (NVIDIA's own Python binding):
   - LDR-FLIP (PNG pairs): all four agree to 3 significant digits;
   - HDR-FLIP (EXR pairs, the exposure range snell chose, passed to the others): all four
     agree to 3 significant digits too. snell hands each tone-mapped exposure to FLIP as
     linear floats, as NVIDIA's float pipeline does.

Ends with `oiio_crosscheck: N passed, M failed`; exit status 1 if any check failed.
Runs in about 10 s.

usage: python tools/oiio_crosscheck.py path/to/snell
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import flip_evaluator
import numpy as np
import OpenImageIO as oiio

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "fixtures"

# Scenes of the pairs: a soft shadow (smooth, noisy penumbra) and glass (sharp refracted
# detail), both fixtures, with the spp that keeps the whole script well under a minute.
SCENES = {"soft_shadow": {"ref_spp": 64, "test_spp": 16}, "glass": {"ref_spp": 16, "test_spp": 4}}
# The biased pair: every light 3 % brighter, a bias far above the noise of these renders.
BIAS = 1.03
# The shifted pair: eye and look-at moved along x by about one pixel at the receiver.
SHIFT = 0.05

# "Agree to 3 digits": relative difference at most 1e-3 (values of exactly 0 must match).
THREE_DIGITS = 1e-3
# snell computes the unpinned exposure range in f64, FLIP in f32: log2 of f32 luminances
# differs by ~1e-6 stops; anything above 1e-4 stops is a different rule.
EXPOSURE_STOPS = 1e-4
# oiiotool prints the FLIP mean with 4 significant digits: its own rounding is up to 5e-4
# relative on top of the 3-digit agreement.
OIIOTOOL_PRINT = 5e-4
# idiff prints mean/RMS/max error with 6 significant digits (%g).
IDIFF_PRINT = 1e-5
# Readback means: f64 sums of the same f32 values in a different order.
MEAN_TOLERANCE = 1e-12
# Scale c of the variance probe TEST = R,G,B + c·sqrt(var): one standard deviation, so the
# f32 rounding of the sum stays far below the probe itself.
PROBE_SIGMAS = 1.0

# Threshold sets for idiff/snell, as command-line words common to both (idiff takes one
# dash, snell two). Chosen so the pairs land on all three verdicts.
THRESHOLDS = {
    "defaults": [],
    "loose": ["fail", "0.05", "failpercent", "1", "warn", "0.01", "warnpercent", "1"],
    "relative": ["fail", "0.004", "failrelative", "0.1", "failpercent", "10", "warn", "0.002",
                 "warnpercent", "5"],
    "hard": ["fail", "0.02", "failpercent", "20", "hardfail", "0.5", "warn", "0.02",
             "hardwarn", "0.1"],
}


@dataclass
class Tally:
    """Counts checks and records failures; prints one line per check."""

    passed: int = 0
    failed: int = 0

    def check(self, ok: bool, what: str) -> bool:
        """Record one check."""
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        print(f"  {'ok  ' if ok else 'FAIL'} {what}")
        return ok


def agree(a: float, b: float, rel: float) -> bool:
    """|a − b| ≤ rel·max(|a|, |b|) (so two zeros agree and a zero agrees only with a zero)."""
    return abs(a - b) <= rel * max(abs(a), abs(b))


def run(cmd: list[str], ok_codes=(0,)) -> subprocess.CompletedProcess:
    """Run a command, capture its output, and insist on an expected exit status."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if p.returncode not in ok_codes:
        raise RuntimeError(f"{' '.join(map(str, cmd))}: exit {p.returncode}\n{p.stderr}")
    return p


class Snell:
    """The snell binary under test."""

    def __init__(self, exe: str):
        self.exe = exe

    def render(self, scene: Path, out: Path, spp: int, seed: int, variance=False) -> Path:
        """Render a scene (single thread: the machine is shared)."""
        cmd = [self.exe, "render", scene, "-o", out, "--spp", spp, "--seed", seed,
               "--threads", "1", "--quiet"]
        run(cmd + (["--variance"] if variance else []))
        return out

    def diff(self, ref: Path, test: Path, extra: list[str], out: Path) -> dict:
        """`snell diff REF TEST ... --json`; exit 0 (pass/warn) or 1 (fail) are both fine."""
        p = run([self.exe, "diff", ref, test, "--json", out, *extra], ok_codes=(0, 1))
        report = json.loads(out.read_text())
        report["exit"] = p.returncode
        return report


def read(path: Path) -> tuple[oiio.ImageSpec, np.ndarray]:
    """OpenImageIO's reading of a file: its spec and all channels (float, or uint8 for PNG)."""
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise RuntimeError(f"OpenImageIO cannot open {path}: {oiio.geterror()}")
    spec = inp.spec()
    pixels = inp.read_image(oiio.UINT8 if spec.format == oiio.UINT8 else oiio.FLOAT)
    inp.close()
    return spec, pixels


def write(path: Path, pixels: np.ndarray, names: list[str]) -> None:
    """Write an image with OpenImageIO (float EXR, or uint8 PNG), channels by name."""
    fmt = oiio.UINT8 if pixels.dtype == np.uint8 else oiio.FLOAT
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], fmt)
    spec.channelnames = tuple(names)
    out = oiio.ImageOutput.create(str(path))
    if out is None or not out.open(str(path), spec) or not out.write_image(pixels):
        raise RuntimeError(f"OpenImageIO cannot write {path}: {oiio.geterror()}")
    out.close()


def channels(spec: oiio.ImageSpec, pixels: np.ndarray, names) -> np.ndarray:
    """The named channels of an image, stacked in the order asked."""
    have = list(spec.channelnames)
    return np.stack([pixels[:, :, have.index(c)] for c in names], axis=-1)


def srgb_decode(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 decoding of encoded values in [0, 1], in f64."""
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4))


def aces_inverse_085() -> float:
    """The x where the tone map reaches 0.85 (FLIP's x_max)."""
    a = 0.6 * 0.6 * 2.51 - 0.85 * 0.6 * 0.6 * 2.43
    b = 0.6 * 0.03 - 0.85 * 0.6 * 0.59
    c = -0.85 * 0.14
    return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)


# --------------------------------------------------------------------------------------------
# 1. Read-back


def readback(snell: Snell, files: list[Path], tmp: Path, t: Tally) -> None:
    """OpenImageIO reads each snell-written file as snell does."""
    for path in files:
        spec, px = read(path)
        names = list(spec.channelnames)
        label = path.name if path.parent.name != "ref" else f"fixtures/ref/{path.name}"
        rep = snell.diff(path, path, ["--flip", "off"], tmp / "self.json")
        t.check((spec.width, spec.height) == (rep["width"], rep["height"]),
                f"{label}: size {spec.width}x{spec.height} (snell {rep['width']}x{rep['height']})")
        if path.suffix == ".png":
            t.check(names[:3] == ["R", "G", "B"] and spec.format == oiio.UINT8,
                    f"{label}: 8-bit {','.join(names)}")
            linear = srgb_decode(px[:, :, :3].astype(np.float64) / 255.0).astype(np.float32)
            mean = float(linear.astype(np.float64).mean())
            copy = tmp / f"copy_{path.name}"
            write(copy, px, names)
        else:
            want = ["R", "G", "B"] + (["variance.R", "variance.G", "variance.B"]
                                      if "variance.R" in names else [])
            t.check(sorted(names) == sorted(want) and spec.format == oiio.FLOAT,
                    f"{label}: float {','.join(names)}")
            rgb = channels(spec, px, "RGB")
            mean = float(rgb.astype(np.float64).mean())
            copy = tmp / f"copy_{path.stem}.exr"
            write(copy, px, names)
        t.check(agree(mean, rep["classic"]["mean_ref"], MEAN_TOLERANCE),
                f"{label}: mean {mean:.9g} = snell's {rep['classic']['mean_ref']:.9g}")
        rt = snell.diff(path, copy, ["--flip", "off", "--verdict", "classic"], tmp / "rt.json")
        t.check(rt["classic"]["max_abs"] == 0.0,
                f"{label}: OpenImageIO's copy differs from it by max {rt['classic']['max_abs']:.3g}")
        if "variance.R" in names:
            variance_probe(snell, path, spec, px, tmp, t, label)


def variance_probe(snell, path, spec, px, tmp: Path, t: Tally, label: str) -> None:
    """snell's statistics from its reading of the variance = ours from OpenImageIO's."""
    rgb = channels(spec, px, "RGB").astype(np.float32)
    var = channels(spec, px, ["variance.R", "variance.G", "variance.B"]).astype(np.float32)
    test = (rgb + PROBE_SIGMAS * np.sqrt(np.maximum(var, 0))).astype(np.float32)
    probe = tmp / "probe.exr"
    write(probe, test, ["R", "G", "B"])
    rep = snell.diff(path, probe, ["--flip", "off", "--verdict", "stats"], tmp / "probe.json")
    s = rep["stats"]
    d = test.astype(np.float64) - rgb.astype(np.float64)
    v = np.maximum(var.astype(np.float64), 0.0)
    live = v > 0
    if not live.any():
        # A deterministic render (regular sampler, no random dimension): every variance is 0,
        # so there is no z to compare; snell must count no values either.
        t.check(s["values"] == 0,
                f"{label}: variance all zero as OpenImageIO reads it; snell counts {s['values']} values")
        return
    z = d[live] / np.sqrt(v[live])
    chi2 = float((z * z).mean())
    zmax = float(np.abs(z).max())
    pooled = [float(d[..., c][live[..., c]].sum() / math.sqrt(v[..., c][live[..., c]].sum()))
              for c in range(3)]
    ok = (s["values"] == int(live.sum()) and agree(s["chi2_per_dof"], chi2, 1e-9)
          and agree(abs(s["max_z_raw"]), zmax, 1e-9)
          and all(agree(a, b, 1e-9) for a, b in zip(s["pooled_z_rgb"], pooled)))
    t.check(ok, f"{label}: variance as snell reads it: chi2/dof {s['chi2_per_dof']:.9f} "
                f"(ours {chi2:.9f}), max|z| {abs(s['max_z_raw']):.6f} ({zmax:.6f}), "
                f"{s['values']} values ({int(live.sum())})")


# --------------------------------------------------------------------------------------------
# Pairs


def scene_variant(name: str, tmp: Path, edit) -> Path:
    """A copy of a fixture scene with an edit applied (no meshes in these scenes)."""
    desc = json.loads((FIXTURES / "scenes" / f"{name}.json").read_text())
    edit(desc)
    out = tmp / f"{name}_{edit.__name__}.json"
    out.write_text(json.dumps(desc))
    return out


def brighter(desc: dict) -> None:
    """Every light BIAS times brighter."""
    for light in desc["lights"]:
        for key in ("radiance", "intensity"):
            if key in light:
                light[key] = [BIAS * x for x in light[key]]


def shifted(desc: dict) -> None:
    """Camera translated by SHIFT along x."""
    for key in ("eye", "look_at"):
        desc["camera"][key][0] += SHIFT


def make_pairs(snell: Snell, tmp: Path, ext: str) -> list[tuple[str, Path, Path]]:
    """(label, REF, TEST) for every scene: identical, noisy, biased, shifted."""
    pairs = []
    for name, cfg in SCENES.items():
        scene = FIXTURES / "scenes" / f"{name}.json"
        ref = snell.render(scene, tmp / f"{name}_ref.{ext}", cfg["ref_spp"], 0)
        noisy = snell.render(scene, tmp / f"{name}_noisy.{ext}", cfg["test_spp"], 1)
        again = snell.render(scene, tmp / f"{name}_again.{ext}", cfg["test_spp"], 1)
        biased = snell.render(scene_variant(name, tmp, brighter), tmp / f"{name}_biased.{ext}",
                              cfg["test_spp"], 1)
        shift = snell.render(scene_variant(name, tmp, shifted), tmp / f"{name}_shifted.{ext}",
                             cfg["test_spp"], 1)
        pairs += [(f"{name} identical", noisy, again), (f"{name} noisy", ref, noisy),
                  (f"{name} biased", ref, biased), (f"{name} shifted", ref, shift)]
    return pairs


# --------------------------------------------------------------------------------------------
# 2. idiff


IDIFF_VERDICT = {"PASS": "PASS", "WARNING": "WARN", "FAILURE": "FAIL"}


def idiff(exe: Path, ref: Path, test: Path, words: list[str]) -> dict:
    """Run OpenImageIO's idiff and parse its report."""
    p = run([exe, *[("-" + w if not w[0].isdigit() else w) for w in words], ref, test],
            ok_codes=(0, 1, 2))
    out = p.stdout
    fig = {}
    for key, pat in (("mean", r"Mean error = (\S+)"), ("rms", r"RMS error = (\S+)"),
                     ("max", r"Max error\s*= (\S+)")):
        m = re.search(pat, out)
        fig[key] = float(m.group(1)) if m else 0.0
    # "N pixels (p%) over T" lines: idiff prints the warning count, then the failure count,
    # each only when it is not zero.
    over = [(int(n), float(thr)) for n, thr in re.findall(r"(\d+) pixels \([^)]*\) over (\S+)", out)]
    fail_thr = float(words[words.index("fail") + 1]) if "fail" in words else 1e-6
    if len(over) == 2:
        fig["warned"], fig["failed"] = over[0][0], over[1][0]
    elif len(over) == 1:
        is_fail = over[0][1] == fail_thr
        fig["warned"], fig["failed"] = (0, over[0][0]) if is_fail else (over[0][0], 0)
    else:
        fig["warned"] = fig["failed"] = 0
    verdict = [line.strip() for line in out.splitlines() if line.strip() in IDIFF_VERDICT]
    fig["verdict"] = IDIFF_VERDICT[verdict[-1]] if verdict else "?"
    fig["text"] = out
    return fig


def idiff_checks(snell: Snell, exe: Path, pairs, tmp: Path, t: Tally) -> None:
    """snell diff --verdict classic and idiff agree on verdict and figures."""
    for label, ref, test in pairs:
        for tname, words in THRESHOLDS.items():
            rep = snell.diff(ref, test, ["--flip", "off", "--verdict", "classic",
                                         *["--" + w if not w[0].isdigit() else w
                                           for w in words]], tmp / "idiff.json")
            c = rep["classic"]
            i = idiff(exe, ref, test, words)
            # idiff skips the figures when the images are identical.
            same_figs = (agree(i["mean"], c["mean_abs"], IDIFF_PRINT)
                         and agree(i["rms"], c["rmse"], IDIFF_PRINT)
                         and agree(i["max"], c["max_abs"], IDIFF_PRINT))
            same_counts = (i["failed"], i["warned"]) == (c["pixels_failed"], c["pixels_warned"])
            t.check(i["verdict"] == rep["verdict"] and same_figs and same_counts,
                    f"{label} [{tname}]: snell {rep['verdict']} / idiff {i['verdict']}; failed "
                    f"{c['pixels_failed']} / {i['failed']}, warned {c['pixels_warned']} / "
                    f"{i['warned']}; mean "
                    f"{c['mean_abs']:.6g} / {i['mean']:.6g}, RMS {c['rmse']:.6g} / {i['rms']:.6g}"
                    f", max {c['max_abs']:.6g} / {i['max']:.6g}")


# --------------------------------------------------------------------------------------------
# 3. FLIP


def oiiotool_flip(exe: Path, ref: Path, test: Path, opts: str) -> float:
    """`oiiotool REF TEST --flipdiff:OPTS`: the printed mean (4 significant digits)."""
    args = [exe, ref, "--ch", "R,G,B", test, "--ch", "R,G,B", f"--flipdiff:{opts}"]
    out = run(args, ok_codes=(0, 1)).stdout
    m = re.search(r"Mean FLIP error\s*=\s*(\S+)", out)
    if not m:
        raise RuntimeError(f"no FLIP mean in oiiotool output:\n{out}")
    return float(m.group(1))


def ibuf_flip(ref: Path, test: Path, **kw) -> float:
    """ImageBufAlgo.FLIP_diff's mean error over R, G, B of both images."""
    r = oiio.ImageBufAlgo.channels(oiio.ImageBuf(str(ref)), ("R", "G", "B"))
    s = oiio.ImageBufAlgo.channels(oiio.ImageBuf(str(test)), ("R", "G", "B"))
    m = oiio.ImageBufAlgo.FLIP_diff(r, s, **kw)
    if m.has_error:
        raise RuntimeError(m.geterror())
    return float(m.get_pixels(oiio.FLOAT)[:, :, 0].astype(np.float64).mean())


def flip_checks(snell: Snell, exe_oiiotool: Path, ldr_pairs, hdr_pairs, tmp: Path,
                t: Tally) -> None:
    """LDR and HDR FLIP means of snell, oiiotool, ImageBufAlgo and flip-evaluator."""
    for label, ref, test in ldr_pairs:
        rep = snell.diff(ref, test, ["--flip", "ldr"], tmp / "flip.json")
        f = rep["flip"]
        ppd = f["pixels_per_degree"]
        _, ev, _ = flip_evaluator.evaluate(str(ref), str(test), "LDR", applyMagma=False,
                                           parameters={"ppd": ppd})
        ib = ibuf_flip(ref, test, hdr=0, ppd=ppd)
        tool = oiiotool_flip(exe_oiiotool, ref, test, f"hdr=0:ppd={ppd}")
        ok = (agree(f["mean"], ev, THREE_DIGITS) and agree(f["mean"], ib, THREE_DIGITS)
              and agree(f["mean"], tool, THREE_DIGITS + OIIOTOOL_PRINT))
        t.check(ok, f"{label} LDR-FLIP: snell {f['mean']:.6f}, flip-evaluator {ev:.6f}, "
                    f"FLIP_diff {ib:.6f}, oiiotool {tool:.4g}")
    x_max = aces_inverse_085()
    for label, ref, test in hdr_pairs:
        rep = snell.diff(ref, test, ["--flip", "hdr"], tmp / "flip.json")
        f = rep["flip"]
        ppd, e = f["pixels_per_degree"], f["exposure"]
        params = {"ppd": ppd, "startExposure": e["start"], "stopExposure": e["stop"],
                  "numExposures": e["count"]}
        r = channels(*read(ref), "RGB").astype(np.float32)
        s = channels(*read(test), "RGB").astype(np.float32)
        # Unpinned, snell chooses the exposure range exactly as FLIP itself does.
        _, _, auto = flip_evaluator.evaluate(r, s, "HDR", applyMagma=False,
                                             parameters={"ppd": ppd})
        same = (abs(auto["startExposure"] - e["start"]) <= EXPOSURE_STOPS
                and abs(auto["stopExposure"] - e["stop"]) <= EXPOSURE_STOPS
                and auto["numExposures"] == e["count"])
        t.check(not f["exposure_pinned"] and same,
                f"{label} HDR-FLIP exposure range: snell {e['start']:.5f}..{e['stop']:.5f} x"
                f"{e['count']}, flip-evaluator {auto['startExposure']:.5f}.."
                f"{auto['stopExposure']:.5f} x{auto['numExposures']}")
        _, ev, _ = flip_evaluator.evaluate(r, s, "HDR", applyMagma=False, parameters=params)
        # OpenImageIO takes the range as the luminances that map to it.
        lum = {"maxluminance": x_max / 2 ** e["start"],
               "medianluminance": x_max / 2 ** e["stop"]}
        ib = ibuf_flip(ref, test, hdr=1, ppd=ppd, **lum)
        tool = oiiotool_flip(exe_oiiotool, ref, test,
                             f"hdr=1:ppd={ppd}:maxluminance={lum['maxluminance']!r}"
                             f":medianluminance={lum['medianluminance']!r}")
        t.check(agree(ev, ib, THREE_DIGITS) and agree(ev, tool, THREE_DIGITS + OIIOTOOL_PRINT),
                f"{label} HDR-FLIP float pipelines: flip-evaluator {ev:.6f}, FLIP_diff {ib:.6f},"
                f" oiiotool {tool:.4g} (exposures {e['start']:.3f}..{e['stop']:.3f} x"
                f"{e['count']})")
        ok = (agree(f["mean"], ev, THREE_DIGITS) and agree(f["mean"], ib, THREE_DIGITS)
              and agree(f["mean"], tool, THREE_DIGITS + OIIOTOOL_PRINT))
        t.check(ok, f"{label} HDR-FLIP snell {f['mean']:.6f}: "
                    f"{100 * (f['mean'] / ev - 1) if ev else 0.0:+.3f} % from flip-evaluator, "
                    f"{100 * (f['mean'] / ib - 1) if ib else 0.0:+.3f} % from FLIP_diff")


# --------------------------------------------------------------------------------------------


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    snell = Snell(sys.argv[1])
    bindir = Path(sys.executable).parent
    tools = {n: Path(shutil.which(n, path=str(bindir)) or shutil.which(n) or n)
             for n in ("idiff", "oiiotool")}
    t = Tally()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        print("== snell render/diff pairs (EXR and PNG)")
        exr_pairs = make_pairs(snell, tmp, "exr")
        png_pairs = make_pairs(snell, tmp, "png")
        extra = [snell.render(FIXTURES / "scenes" / "soft_shadow.json", tmp / "with_var.exr",
                              16, 2, variance=True)]
        mapped = tmp / "flip_map.png"
        run([snell.exe, "diff", exr_pairs[1][1], exr_pairs[1][2], "--map", mapped],
            ok_codes=(0, 1))
        print("== 1. OpenImageIO reads what snell writes")
        files = ([p for _, _, p in exr_pairs[:2]] + [exr_pairs[1][1]] + extra
                 + [p for _, _, p in png_pairs[:2]] + [png_pairs[1][1], mapped]
                 + sorted((FIXTURES / "ref").glob("*.exr")))
        readback(snell, files, tmp, t)
        print("== 2. snell diff vs idiff (EXR pairs)")
        idiff_checks(snell, tools["idiff"], exr_pairs, tmp, t)
        print("== 3. FLIP: snell vs oiiotool --flipdiff, ImageBufAlgo.FLIP_diff, flip-evaluator")
        flip_checks(snell, tools["oiiotool"], png_pairs, exr_pairs, tmp, t)
    print(f"oiio_crosscheck: {t.passed} passed, {t.failed} failed")
    return 1 if t.failed else 0


if __name__ == "__main__":
    sys.exit(main())
