#!/usr/bin/env bash
# IQA benchmark: times every metric of the `iqa` plugin library on the 256x256 pairs of
# tests/data/iqa, pinned to one core, and prints the JSON lines followed by a per-metric table
# (median seconds over the pairs) and the all-eight total per pair.
#
# Usage: bench/iqa/run.sh BUILD_DIR [--reps N]   (BUILD_DIR must hold the targets iqa and iqa_bench)
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/iqa/run.sh BUILD_DIR [--reps N]}" && pwd)
shift
OUT=$(mktemp)
trap 'rm -f "$OUT"' EXIT
taskset -c 0 "$BUILD/bin/iqa_bench" --plugin-dir "$BUILD/lib/inklearn/plugins" "$@" | tee "$OUT"
python3 - "$OUT" <<'PY'
import json, statistics, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
per = {}
for r in rows:
    per.setdefault(r["impl"], []).append(r["median_s"])
print("\nmetric   median ms (min over pairs .. max over pairs)")
for impl, values in per.items():
    print(f"{impl:8s} {statistics.median(values) * 1e3:8.2f}  ({min(values) * 1e3:.2f} .. {max(values) * 1e3:.2f})")
PY
