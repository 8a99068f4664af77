#!/usr/bin/env bash
# Runs the mixture benchmarks and writes their JSON lines to bench/mixtures/results/.
# Usage: bench/mixtures/run.sh [BUILD_DIR]   (default: build). Single-threaded; the fuzzy study
# (12 variants x 61 characters) dominates: ~20 min on an idle core.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
bin="$build/bin/mixture_bench"
out="$here/results"
mkdir -p "$out"
cmake --build "$build" --target mixture_bench -j2
for task in fit scaling auto fuzzy; do
  echo "== $task" >&2
  taskset -c 0 "$bin" "$task" --plugins "$build/lib/inklearn/plugins" | tee "$out/$task.jsonl"
done
