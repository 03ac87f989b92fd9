#!/usr/bin/env bash
# cargo-mutants over every module of the tracer crate (snell-core), with the fast `mutants`
# profile (Cargo.toml) and the library's unit tests, with every feature on (the `schema` module is
# behind one). `core/src/mutant/` is left out: it is the
# hand-written mutant catalogue, inert unless `--mutant` names one, so mutating it tests nothing.
#
# All of snell-core is about 2 900 mutants at 15-40 s each on one core (well over 10 hours), so
# the mutants run in a random order (`--shuffle`): stopped at any point, the mutants tested so
# far are a uniform random sample of the whole, and their kill rate estimates the whole's.
# `--iterate` on the same OUTDIR goes on where a run stopped (it skips mutants already caught).
# The survivors of these unit tests go on to `tools/mutants_validate.sh`, which asks `snell
# validate` about each. docs/validation.md#cargo-mutants has the method and the figures.
#
# usage: tools/cargo_mutants.sh [OUTDIR] [extra cargo-mutants args, e.g. --iterate, --shard 0/8]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/cargo-mutants-out}
shift || true
# An absolute target directory: cargo-mutants builds in a copy of the tree, and a relative one
# would start cold in every copy.
target=$(realpath -m "${CARGO_TARGET_DIR:-target}")/cargo-mutants
CARGO_TARGET_DIR=$target cargo mutants --profile mutants \
    -p snell-core --all-features -e 'core/src/mutant/**' --shuffle \
    --timeout 120 -j 1 -o "$out" "$@" -- --lib
