"""Render one scene of a `snell conformance export --format mitsuba` with Mitsuba 3 (pinned in
tools/requirements-peers.txt) into a float EXR with channels R, G, B: the `mitsuba[:VARIANT]`
renderer of `snell conformance run`, which calls it once per scene as

    python tools/mitsuba_conformance.py --variant scalar_rgb SCENE.xml OUT.exr SPP SEED

`SPP` and `SEED` are passed to `mi.render` (they equal the ones in the scene file; the
manifest's seed is the scene's, reduced below 2**31). The variant is `scalar_rgb` by default;
`llvm_ad_rgb` needs libLLVM (exit status 2 with the reason when it is missing). Every scene
convention this relies on is documented in check/src/conformance/translate_mitsuba.rs and
docs/conformance.md.

Exit status: 0 rendered, 2 bad input or Mitsuba unavailable.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("spp", type=int)
    ap.add_argument("seed", type=int)
    a = ap.parse_args()
    try:
        import mitsuba as mi
    except ImportError as e:
        print(f"mitsuba_conformance: cannot import mitsuba ({e}); install "
              "tools/requirements-peers.txt", file=sys.stderr)
        return 2
    if a.variant not in mi.variants():
        print(f"mitsuba_conformance: variant {a.variant!r} not in {mi.variants()}",
              file=sys.stderr)
        return 2
    try:
        mi.set_variant(a.variant)
    except Exception as e:  # noqa: BLE001 - e.g. llvm_ad_rgb without libLLVM
        print(f"mitsuba_conformance: variant {a.variant} unavailable: {e}", file=sys.stderr)
        return 2
    try:
        scene = mi.load_file(a.scene)
    except Exception as e:  # noqa: BLE001 - Mitsuba's parse errors name the file and line
        print(f"mitsuba_conformance: {a.scene}: {e}", file=sys.stderr)
        return 2
    img = mi.render(scene, spp=a.spp, seed=a.seed)
    bmp = mi.Bitmap(img, pixel_format=mi.Bitmap.PixelFormat.RGB)
    # Atomic: write beside the target, then rename.
    d = os.path.dirname(os.path.abspath(a.out))
    fd, tmp = tempfile.mkstemp(suffix=".exr", dir=d)
    os.close(fd)
    try:
        bmp.write(tmp)
        os.replace(tmp, a.out)
    except Exception as e:  # noqa: BLE001
        os.unlink(tmp)
        print(f"mitsuba_conformance: cannot write {a.out}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
