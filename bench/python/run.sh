#!/usr/bin/env bash
# Benchmarks of the Python module (README.md here): fit_mixture call overhead, GaussianMixture vs
# scikit-learn on 1e5 3-D points, two fits in two threads. Prints one JSON line per measurement.
#
# Usage: bench/python/run.sh BUILD_DIR [--reps-scale X] [--iters N] [--skip-sklearn]
# (BUILD_DIR must hold the target inklearn_python, i.e. BUILD_DIR/python/inklearn.)
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/python/run.sh BUILD_DIR [--reps-scale X] [--iters N]}" && pwd)
shift
HERE=$(cd "$(dirname "$0")" && pwd)
PYTHON=${PYTHON:-/usr/bin/python3}
# One thread in every BLAS numpy may use (scikit-learn is also held to one by threadpoolctl).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 BLIS_NUM_THREADS=1
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH="$BUILD/python" "$PYTHON" "$HERE/python_bench.py" "$@"
