#!/usr/bin/env bash
# Configures and builds inklearn into BUILD_DIR (default: build/), always with warnings as errors,
# so the demo's build and the test suite's build are one and the same.
#   scripts/build.sh [--target T]... [CMAKE_ARGS...]     (no --target: everything)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${INKLEARN_BUILD_DIR:-$root/build}
targets=()
while [ $# -gt 0 ] && [ "$1" = "--target" ]; do targets+=(--target "$2"); shift 2; done
# ccache: paths relative to the checkout, so clones in other folders (CI) share the cache.
export CCACHE_BASEDIR=$root CCACHE_NOHASHDIR=true
# Ninja for a new build folder (an existing one keeps its generator): it compiles every target's
# objects as soon as their sources are ready, where Make first waits for the target's dependencies
# to be linked, so both cores stay busy from the first file on.
generator=()
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
mkdir -p "$build"
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DINKLEARN_WERROR=ON "$@" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; echo "build.sh: cmake configure failed (log above)"; exit 1; }
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
