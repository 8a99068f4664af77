#!/usr/bin/env bash
# Runs the dmp benchmark against the plugins of a build tree: bench/dmp/run.sh BUILD_DIR
# The demo is the first CShape demonstration of LASA, read from $INKLEARN_LASA_DIR or
# ../shared/data/lasa/mat next to the checkout; without it, a synthetic curve of the same size.
# Prints one JSON line per measurement, then the peers' anchor figures (marked as such).
set -euo pipefail
build=${1:?usage: bench/dmp/run.sh BUILD_DIR}
exe="$build/bin/bench_dmp"
if [[ ! -x $exe ]]; then
  echo "bench/dmp/run.sh: $exe not found; build it with: cmake --build $build --target bench_dmp dmp" >&2
  exit 1
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
lasa="${INKLEARN_LASA_DIR:-$here/../../../shared/data/lasa/mat}/CShape.mat"
if [[ -f $lasa ]]; then
  exec "$exe" "$build/lib/inklearn/plugins" "$lasa"
fi
echo "bench/dmp/run.sh: $lasa not found; using the synthetic demo" >&2
exec "$exe" "$build/lib/inklearn/plugins"
