#!/usr/bin/env bash
# Configures and builds inklearn into BUILD_DIR (default: build/). Extra arguments go to cmake.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${INKLEARN_BUILD_DIR:-$root/build}
# ccache: paths relative to the checkout, so clones in other folders (CI) share the cache.
export CCACHE_BASEDIR=$root CCACHE_NOHASHDIR=true
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; echo "build.sh: cmake configure failed (log above)"; exit 1; }
cmake --build "$build" -j"$(nproc)"
