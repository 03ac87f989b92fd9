"""Render one scene of a `snell conformance export --format mitsuba` with Mitsuba 3 (pinned in
tools/requirements-peers.txt) into a float EXR with channels R, G, B: the `mitsuba[:VARIANT]`
renderer of `snell conformance run`, which calls it once per scene as

    python tools/mitsuba_conformance.py --variant scalar_rgb SCENE.xml OUT.exr SPP SEED

`SPP` and `SEED` are passed to `mi.render` (they equal the ones in the scene file; the
manifest's seed is the scene's, reduced below 2**31). The variant is `scalar_rgb` by default.
`llvm_*` variants need libLLVM >= 16 (Dr.Jit's LLVM backend aborts on 14): the script uses
DRJIT_LIBLLVM_PATH when it is set, else the newest libLLVM-16..20 it finds in the system's
library directories or in target/llvm/ (where tools/fetch_libllvm.sh unpacks Debian's
libllvm19 without installing it), and exits with status 2 and the way to get one when there is
none. Every scene convention this relies on is documented in
check/src/conformance/translate_mitsuba.rs and docs/conformance.md.

Exit status: 0 rendered, 2 bad input or Mitsuba unavailable.
"""

from __future__ import annotations

import argparse
import glob
import os
import re
import sys
import tempfile

# Dr.Jit's LLVM backend needs libLLVM >= 16 (with 14 it aborts: `Cannot select: fmaximum`).
LLVM_MIN, LLVM_MAX = 16, 20
HERE = os.path.dirname(os.path.abspath(__file__))
LLVM_DIRS = [
    os.path.join(HERE, "..", "target", "llvm", "root", "usr", "lib", "x86_64-linux-gnu"),
    "/usr/lib/x86_64-linux-gnu",
    "/usr/lib64",
    "/usr/lib",
    "/usr/local/lib",
] + sorted(glob.glob("/usr/lib/llvm-*/lib"))


def find_libllvm() -> str | None:
    """The newest libLLVM-N.so* with LLVM_MIN <= N <= LLVM_MAX in LLVM_DIRS, or None."""
    found = []
    for d in LLVM_DIRS:
        for path in glob.glob(os.path.join(d, "libLLVM-*.so*")) + glob.glob(
                os.path.join(d, "libLLVM.so.*")):
            m = re.search(r"libLLVM(?:-|\.so\.)(\d+)", os.path.basename(path))
            if m and LLVM_MIN <= int(m.group(1)) <= LLVM_MAX:
                found.append((int(m.group(1)), os.path.realpath(path)))
    return max(found)[1] if found else None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("spp", type=int)
    ap.add_argument("seed", type=int)
    a = ap.parse_args()
    if a.variant.startswith("llvm") and not os.environ.get("DRJIT_LIBLLVM_PATH"):
        lib = find_libllvm()
        if lib is None:
            print(f"mitsuba_conformance: variant {a.variant} needs libLLVM {LLVM_MIN}..{LLVM_MAX} "
                  "and none was found; install Debian's libllvm19 (apt-get install libllvm19), "
                  "or unpack it without installing (bash tools/fetch_libllvm.sh), or set "
                  "DRJIT_LIBLLVM_PATH to a libLLVM.so of version >= 16", file=sys.stderr)
            return 2
        os.environ["DRJIT_LIBLLVM_PATH"] = lib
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
