#!/usr/bin/env bash
# cargo-mutants over the core numeric modules, with the fast `mutants` profile (Cargo.toml) and
# the library's unit tests. Takes ~60 min on 2 shared cores (286 mutants, ~10-15 s each).
# `--iterate` re-tests only what a previous run in the same output directory missed.
# usage: tools/cargo_mutants.sh [OUTDIR] [extra cargo-mutants args, e.g. --iterate]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/cargo-mutants-out}
shift || true
CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}/cargo-mutants cargo mutants --profile mutants \
    -p snell-core -f core/src/math/fp.rs -f core/src/primitive/intervals.rs -f core/src/sampling/patterns.rs \
    -f core/src/geometry/sphere.rs -f core/src/integrator/optics.rs \
    --timeout 120 -j 1 -o "$out" "$@" -- --lib
