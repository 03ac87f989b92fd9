#!/usr/bin/env bash
# Cost of the distribution/instancing/CSG machinery on scenes that use none of it: callgrind
# instruction counts (repeatable, unlike seconds on a shared machine) of `snell render` at the
# core-tracer commit and at HEAD, single thread, same scenes and settings.
# usage: tools/bench_core_path.sh [CORE_COMMIT]
set -euo pipefail
cd "$(dirname "$0")/.."
core=${1:-0b26e6e}
wt=target/core-worktree
if [ ! -d "$wt" ]; then git worktree add -q --detach "$wt" "$core"; fi
(cd "$wt" && CARGO_TARGET_DIR=../core-target cargo build --release --quiet)
cargo build --release --quiet
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" render "$2" -o target/bench-core.exr \
        --spp 16 --threads 1 --quiet 2>&1 | grep -oE 'Collected : [0-9]+' | grep -oE '[0-9]+'
}
printf '%-10s %15s %15s %8s\n' scene "core ($core)" HEAD ratio
for s in spheres mirror mesh; do
    a=$(count target/core-target/release/snell "fixtures/scenes/$s.json")
    b=$(count target/release/snell "fixtures/scenes/$s.json")
    printf '%-10s %15s %15s %8.4f\n' "$s" "$a" "$b" "$(python3 -c "print($b/$a)")"
done
