#!/usr/bin/env bash
# IQA benchmark: times every metric of the `iqa` plugin library on the 256x256 pairs of
# tests/data/iqa, pinned to one core, and prints the JSON lines followed by a per-metric table
# (medians over the four pairs of the wall-clock median and of the CPU time per run) and the
# all-eight total per pair ("iqa").
#
# Usage: bench/iqa/run.sh BUILD_DIR [--reps N]   (BUILD_DIR must hold the targets iqa and iqa_bench)
# IQA_BENCH_CPU=K pins to core K (default 1: on the shared 2-core machine core 0 also serves
# more interrupts and measured less steadily).
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/iqa/run.sh BUILD_DIR [--reps N]}" && pwd)
shift
[ -x "$BUILD/bin/iqa_bench" ] ||
  { echo "bench/iqa/run.sh: $BUILD/bin/iqa_bench not found; build it with: cmake --build $BUILD --target iqa_bench iqa" >&2; exit 1; }
OUT=$(mktemp)
trap 'rm -f "$OUT"' EXIT
taskset -c "${IQA_BENCH_CPU:-1}" "$BUILD/bin/iqa_bench" --plugin-dir "$BUILD/lib/inklearn/plugins" "$@" | tee "$OUT"
python3 - "$OUT" <<'PY'
import json, statistics, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
wall, cpu = {}, {}
for r in rows:
    wall.setdefault(r["impl"], []).append(r["median_s"])
    cpu.setdefault(r["impl"], []).append(r["cpu_mean_s"])
print("\nmetric   wall ms  cpu ms   (cpu ms: min .. max over pairs)")
for impl in wall:
    c = cpu[impl]
    print(f"{impl:8s} {statistics.median(wall[impl]) * 1e3:7.2f} {statistics.median(c) * 1e3:7.2f}"
          f"   ({min(c) * 1e3:.2f} .. {max(c) * 1e3:.2f})")
PY
