"""OpenImageIO reads back what snell writes.

Renders a fixture scene to EXR (with variance channels) and to PNG, then checks with
OpenImageIO, an independent reader: channel names, size, float type, finite non-negative
values, the variance channels' degrees of freedom in the layer attribute `snell:varianceDof`
(an int: 3 for the 4 spp rendered here, in 4 batches of one sample), and that the PNG preview is the sRGB encoding of the clamped EXR to within one 8-bit
step. Exit status 1 on any mismatch.

usage: python tools/oiio_readback.py path/to/snell
"""

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import OpenImageIO as oiio


def srgb(x):
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def main() -> int:
    snell = sys.argv[1]
    failures = []
    checks = 0
    with tempfile.TemporaryDirectory() as d:
        for scene in sorted(Path("fixtures/scenes").glob("*.json")):
            exr = Path(d) / f"{scene.stem}.exr"
            png = Path(d) / f"{scene.stem}.png"
            for out, extra in ((exr, ["--variance"]), (png, [])):
                subprocess.run(
                    [snell, "render", str(scene), "-o", str(out), "--quiet", "--spp", "4", *extra],
                    check=True,
                    stdout=subprocess.DEVNULL,
                )
            inp = oiio.ImageInput.open(str(exr))
            if inp is None:
                failures.append(f"{exr.name}: OpenImageIO cannot open: {oiio.geterror()}")
                continue
            spec = inp.spec()
            names = list(spec.channelnames)
            pixels = inp.read_image(oiio.FLOAT)
            inp.close()
            checks += 1
            expected = {"R", "G", "B", "variance.R", "variance.G", "variance.B"}
            if set(names) != expected:
                failures.append(f"{exr.name}: channels {names}, expected {sorted(expected)}")
                continue
            if spec.format != oiio.FLOAT:
                failures.append(f"{exr.name}: stored as {spec.format}, expected float")
            dof = spec.getattribute("snell:varianceDof")
            if dof != 3 or not isinstance(dof, int):
                failures.append(f"{exr.name}: snell:varianceDof is {dof!r}, expected the int 3")
            if not np.all(np.isfinite(pixels)) or np.any(pixels < 0):
                failures.append(f"{exr.name}: non-finite or negative values")
            rgb = np.stack([pixels[:, :, names.index(c)] for c in "RGB"], axis=-1)
            if rgb.mean() <= 0:
                failures.append(f"{exr.name}: image is black")
            pin = oiio.ImageInput.open(str(png))
            if pin is None:
                failures.append(f"{png.name}: OpenImageIO cannot open: {oiio.geterror()}")
                continue
            prgb = pin.read_image(oiio.UINT8)
            pspec = pin.spec()
            pin.close()
            checks += 1
            if (pspec.width, pspec.height) != (spec.width, spec.height):
                failures.append(f"{png.name}: size {pspec.width}x{pspec.height} != EXR's")
                continue
            want = np.round(srgb(rgb) * 255.0)
            worst = np.abs(prgb[:, :, :3].astype(np.float64) - want).max()
            if worst > 1.0:
                failures.append(f"{png.name}: preview differs from sRGB(EXR) by {worst} steps")
            print(f"  {scene.stem}: {spec.width}x{spec.height}, channels {sorted(names)}, "
                  f"variance dof {dof}, mean {rgb.mean():.4f}, PNG within {worst:.0f} step(s) of sRGB(EXR)")
    for f in failures:
        print("FAIL", f)
    print(f"oiio_readback: {checks - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
