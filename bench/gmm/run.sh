#!/usr/bin/env bash
# GMM EM benchmark: inklearn `gmm` and Armadillo gmm_full (gmm_em_bench) and scikit-learn
# GaussianMixture (sklearn_gmm.py) on the same data and the same initial mixtures, one thread
# each. Prints every JSON line, then a ratio summary.
#
# Usage: bench/gmm/run.sh BUILD_DIR [--sizes 1000,10000,100000] [--iters 100] [--reps-scale 1]
# (BUILD_DIR must hold the targets gmm and gmm_em_bench.)
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/gmm/run.sh BUILD_DIR [--sizes LIST] [--iters N] [--reps-scale X]}" && pwd)
shift
[ -x "$BUILD/bin/gmm_em_bench" ] ||
  { echo "bench/gmm/run.sh: $BUILD/bin/gmm_em_bench not found; build it with: cmake --build $BUILD --target gmm_em_bench gmm" >&2; exit 1; }
HERE=$(cd "$(dirname "$0")" && pwd)
# Debian's interpreter, the one python3-sklearn installs into (a pyenv python3 may come first on PATH).
PYTHON=${PYTHON:-/usr/bin/python3}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# One thread everywhere: OpenMP (Armadillo, if ever built with it) and every BLAS numpy may use.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 BLIS_NUM_THREADS=1

"$BUILD/bin/gmm_em_bench" --out "$WORK" --plugin-dir "$BUILD/lib/inklearn/plugins" "$@" | tee "$WORK/results.jsonl"
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE protect old OpenBLAS builds elsewhere on this machine but
# slow a current numpy: unset for this one command only (the "blas" field says what numpy ran).
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$PYTHON" "$HERE/sklearn_gmm.py" --data "$WORK" "$@" |
  tee -a "$WORK/results.jsonl"
"$PYTHON" "$HERE/summarise.py" < "$WORK/results.jsonl"
