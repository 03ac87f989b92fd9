#!/usr/bin/env bash
# Re-render the README gallery: every fixture scene at its own settings, to docs/gallery/NAME.png.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
for scene in fixtures/scenes/*.json; do
    name=$(basename "$scene" .json)
    target/release/snell render "$scene" -o "docs/gallery/$name.png" --quiet
done
