#!/usr/bin/env bash
# The whole test suite, as the README gives it. Installs what it needs itself (a Python virtual
# environment with the pinned cross-check packages), then runs, in order: formatting and lint
# checks, every crate's tests, the Python cross-checks against OpenImageIO, and snell's own
# validation suite.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo test --workspace"
cargo test --workspace --quiet 2>&1 | tee target/cargo-test.log | grep -E '^(test result|error|failures|---- )' || true
if grep -qE 'test result: FAILED|^error' target/cargo-test.log; then
    cat target/cargo-test.log
    exit 1
fi

step "release build"
cargo build --release --quiet

step "Python tools (target/venv, tools/requirements.txt)"
venv=target/venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tools/requirements.txt

step "OpenImageIO reads what snell writes"
"$venv/bin/python" tools/oiio_readback.py target/release/snell

step "Embree agrees with snell intersect (and the snell/Embree speed ratio)"
"$venv/bin/python" tools/embree_crosscheck.py target/release/snell
step "OpenImageIO cross-check: read-back, idiff, FLIP (oiiotool, flip-evaluator)"
"$venv/bin/python" tools/oiio_crosscheck.py target/release/snell | tee target/oiio-crosscheck.log | grep -E '^(  FAIL|==|oiio_crosscheck:)'

step "snell validate (JUnit report checked by junitparser)"
mkdir -p target/junit
target/release/snell validate --quiet --junit target/junit/validate.xml
ncases=$(target/release/snell validate --list | grep -cE ' α [-0-9]')
"$venv/bin/python" tools/junit_check.py target/junit/validate.xml --tests "$ncases" --property profile=quick
# A report of a mutant says so, and its failures carry statistic, p and α.
if target/release/snell validate --quiet --only 'stability.tir.*' --mutant no-tir --junit target/junit/mutant.xml >/dev/null; then
    echo "mutant no-tir not caught"; exit 1
fi
"$venv/bin/python" tools/junit_check.py target/junit/mutant.xml --some-failures \
    --tests "$(target/release/snell validate --list --only 'stability.tir.*' | grep -cE ' α [-0-9]')" --property mutant=no-tir

step "sharded calibration joined by snell merge equals one run"
cal=target/junit/cal
mkdir -p "$cal"
only='fresnel.*stochastic'
target/release/snell validate --quiet --calibrate --seeds 6 --only "$only" --json "$cal/one.json" >/dev/null
for i in 1 2 3; do
    target/release/snell validate --quiet --calibrate --seeds 6 --only "$only" --shard "$i/3" --json "$cal/part$i.json" >/dev/null
done
target/release/snell merge "$cal"/part{3,1,2}.json -o "$cal/all.json" --junit target/junit/calibration.xml >/dev/null
"$venv/bin/python" -c 'import json, sys; a, b = (json.load(open(f)) for f in sys.argv[1:]); sys.exit(a["calibration"] != b["calibration"] or a["runs"] != b["runs"])' "$cal/one.json" "$cal/all.json"
"$venv/bin/python" tools/junit_check.py target/junit/calibration.xml --tests 3

step "snell validate --mutants (every injected bug caught; ~1 min)"
target/release/snell validate --quiet --mutants

step "snell conformance: Mitsuba 3 passes (scalar_rgb, llvm_ad_rgb); each mistranslation fails by its case (target/venv-peers, ~4 min)"
peers=target/venv-peers
if [ ! -x "$peers/bin/python" ]; then
    python3 -m venv "$peers"
fi
"$peers/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r tools/requirements.txt -r tools/requirements-peers.txt
conf=target/conformance
rm -rf "$conf"
mkdir -p "$conf"
target/release/snell conformance export "$conf/mitsuba" --format mitsuba --quiet >/dev/null
target/release/snell conformance run "$conf/mitsuba" --renderer mitsuba:scalar_rgb \
    --python "$peers/bin/python" --quiet
# llvm_ad_rgb needs libLLVM >= 16 (19 on CPUs without AVX-512): Debian's libllvm19, unpacked into target/llvm (no install).
# Mitsuba 3.9.1's llvm_ad_rgb renders the furnace sphere 0.15 % dark (z = -7.0 here; scalar_rgb
# passes it; docs/conformance.md): that case may fail (it is reported), every other must pass.
# It is allowed, not required, to fail: the JIT's code (and so its rounding) follows the CPU.
llvm_known="refraction.sphere.furnace"
if bash tools/fetch_libllvm.sh >/dev/null; then
    status=0
    target/release/snell conformance run "$conf/mitsuba" --renderer mitsuba:llvm_ad_rgb \
        --python "$peers/bin/python" --renders "$conf/mitsuba/llvm" --quiet \
        --json "$conf/llvm.json" >/dev/null || status=$?
    failed=$("$peers/bin/python" -c 'import json, sys; print(" ".join(sorted(c["id"] for c in json.load(open(sys.argv[1]))["cases"] if not c["pass"])))' "$conf/llvm.json")
    unknown=$(for id in $failed; do [ "$id" = "$llvm_known" ] || echo "$id"; done)
    if [ "$status" -gt 1 ] || [ -n "$unknown" ]; then
        echo "llvm_ad_rgb: exit $status, failed [$failed]; only [$llvm_known] may fail"
        exit 1
    fi
    echo "llvm_ad_rgb: every case passed${failed:+ but [$failed] (known: docs/conformance.md)}"
else
    echo "llvm_ad_rgb: not run (libllvm19 could not be fetched: see docs/conformance.md)"
fi
# Each mistranslation must fail (exit 1) with exactly the cases that pose what it breaks.
mistranslation() {
    local m=$1 want=$2 status=0
    target/release/snell conformance export "$conf/$m" --format mitsuba --mistranslate "$m" \
        --quiet >/dev/null
    target/release/snell conformance run "$conf/$m" --renderer mitsuba:scalar_rgb \
        --python "$peers/bin/python" --quiet --json "$conf/$m.json" >/dev/null || status=$?
    local failed
    failed=$("$peers/bin/python" -c 'import json, sys; print(" ".join(sorted(c["id"] for c in json.load(open(sys.argv[1]))["cases"] if not c["pass"])))' "$conf/$m.json")
    if [ "$status" -ne 1 ] || [ "$failed" != "$want" ]; then
        echo "conformance: mistranslation $m: exit $status (want 1), failed [$failed], want [$want]"
        exit 1
    fi
    echo "mistranslation $m: fails [$failed]"
}
mistranslation gaussian "antialiasing.disk.jittered.profile antialiasing.edge.image.profile convergence.strips.jittered convergence.strips.random depth_of_field.disk.edge_image.profile fresnel.exact.stochastic fresnel.exact.stochastic_normal instancing.ellipse.silhouette.profile"
mistranslation dimmer "antialiasing.disk.jittered antialiasing.disk.jittered.profile antialiasing.edge.image antialiasing.edge.image.profile beer.slab.stochastic convergence.strips.jittered depth_of_field.disk.edge_image depth_of_field.disk.edge_image.profile fresnel.exact.stochastic fresnel.exact.stochastic_normal instancing.ellipse.silhouette instancing.ellipse.silhouette.profile refraction.sphere.furnace soft_shadows.penumbra.image soft_shadows.unoccluded.image"
mistranslation ior "fresnel.exact.stochastic_normal refraction.sphere.furnace"
mistranslation flipped "beer.slab.stochastic convergence.strips.jittered convergence.strips.random fresnel.exact.stochastic fresnel.exact.stochastic_normal soft_shadows.penumbra.image soft_shadows.unoccluded.image"
mistranslation diameter "depth_of_field.disk.edge_image depth_of_field.disk.edge_image.profile"

step "snell fixtures check (references in fixtures/ref; JUnit report checked)"
target/release/snell fixtures check --quiet --junit target/junit/fixtures.xml
"$venv/bin/python" tools/junit_check.py target/junit/fixtures.xml --tests "$(ls fixtures/scenes/*.json | wc -l)"

# The plain closing line CI counts: every step above passed.
passed=$(grep -hoE 'test result: ok\. [0-9]+ passed' target/cargo-test.log | awk '{s+=$4} END {print s+0}')
echo "tools/test.sh: ${passed} passed, 0 failed"
