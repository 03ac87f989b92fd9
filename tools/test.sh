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

step "snell validate"
target/release/snell validate --quiet

step "snell validate --mutants (every injected bug caught; ~1 min)"
target/release/snell validate --quiet --mutants

step "snell conformance: Mitsuba 3 scalar_rgb passes; a 1 % dimmer light fails (target/venv-peers, ~1 min)"
peers=target/venv-peers
if [ ! -x "$peers/bin/python" ]; then
    python3 -m venv "$peers"
fi
"$peers/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r tools/requirements.txt -r tools/requirements-peers.txt
rm -rf target/conformance-mitsuba target/conformance-dimmer
target/release/snell conformance export target/conformance-mitsuba --format mitsuba --quiet >/dev/null
target/release/snell conformance run target/conformance-mitsuba --renderer mitsuba:scalar_rgb \
    --python "$peers/bin/python" --quiet
target/release/snell conformance export target/conformance-dimmer --format mitsuba \
    --mistranslate dimmer --quiet >/dev/null
status=0
target/release/snell conformance run target/conformance-dimmer --renderer mitsuba:scalar_rgb \
    --python "$peers/bin/python" --quiet >/dev/null || status=$?
if [ "$status" -ne 1 ]; then
    echo "conformance: the 1 % dimmer Mitsuba light was not caught (exit $status, want 1)"
    exit 1
fi

step "snell fixtures check (references in fixtures/ref)"
target/release/snell fixtures check --quiet

# The plain closing line CI counts: every step above passed.
passed=$(grep -hoE 'test result: ok\. [0-9]+ passed' target/cargo-test.log | awk '{s+=$4} END {print s+0}')
echo "tools/test.sh: ${passed} passed, 0 failed"
