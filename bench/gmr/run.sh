#!/usr/bin/env bash
# Runs the gmr benchmark against the plugins of a build tree: bench/gmr/run.sh BUILD_DIR
# Prints one JSON line per measurement, then the peers' anchor figures (marked as such).
set -euo pipefail
build=${1:?usage: bench/gmr/run.sh BUILD_DIR}
exe="$build/bin/bench_gmr"
if [[ ! -x $exe ]]; then
  echo "bench/gmr/run.sh: $exe not found; build it with: cmake --build $build --target bench_gmr gmr" >&2
  exit 1
fi
exec "$exe" "$build/lib/inklearn/plugins"
