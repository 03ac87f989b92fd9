#!/usr/bin/env bash
# Unpack Debian's libllvm19 into target/llvm/root without installing it (no root needed beyond
# what `apt-get download` needs: the package lists), for Mitsuba 3's llvm_* variants, whose
# Dr.Jit backend needs libLLVM >= 16 (Debian 12's default libLLVM 14 aborts). 19, not 16: on a
# CPU without AVX-512, libLLVM 16 aborts on Dr.Jit's scalar f32 minimum ("LLVM ERROR: Cannot
# select: f32 = fminimum"); 19 lowers it. Prints the library's path;
# tools/mitsuba_conformance.py finds it there by itself (the newest it sees).
set -euo pipefail
cd "$(dirname "$0")/.."
dest=target/llvm
lib="$dest/root/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
if [ ! -f "$lib" ]; then
    mkdir -p "$dest"
    (cd "$dest" && apt-get download libllvm19 >/dev/null 2>&1 || { apt-get update -qq && apt-get download libllvm19; })
    for deb in "$dest"/libllvm19_*.deb; do
        dpkg -x "$deb" "$dest/root"
    done
fi
# Every library it needs must resolve.
if ldd "$lib" | grep -q 'not found'; then
    ldd "$lib" | grep 'not found' >&2
    exit 2
fi
echo "$lib"
