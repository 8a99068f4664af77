#!/usr/bin/env bash
# Two builds on one study at the same time, one per core: the fair comparison on a machine whose
# speed drifts by 10-15 % within hours (a run of one build after the other measures the drift as
# much as the change). Each round runs `inklearn bench STUDY --jobs 1` of OLD_BUILD and of
# NEW_BUILD at once, each pinned to its own core with taskset, the cores swapped every round, into
# fresh temporary folders; it prints one JSON line per round (wall seconds of each, and the mean
# seconds of a whole run per variant from each study's timings.csv) and a last line with the
# medians of the per-round ratios NEW / OLD, of the wall times and of one item's runs (the sum
# over the variants of their mean run seconds), and how many per-run metric values differ
# between the two builds' runs.jsonl (0 when the change keeps every result).
#
# Usage: bench/study/pair.sh OLD_BUILD NEW_BUILD [STUDY.json] [ROUNDS]   (default configs/table2-60.json, 2)
set -euo pipefail
USAGE="usage: bench/study/pair.sh OLD_BUILD NEW_BUILD [STUDY.json] [ROUNDS]"
build_dir() {
  [ -d "$1" ] || { echo "pair.sh: $1 is not a folder ($USAGE)" >&2; exit 2; }
  (cd "$1" && pwd)
}
OLD=$(build_dir "${1:?$USAGE}")
NEW=$(build_dir "${2:?$USAGE}")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
STUDY=${3:-$ROOT/configs/table2-60.json}
ROUNDS=${4:-2}
[ "$(nproc)" -ge 2 ] || { echo "pair.sh: needs two cores (one per build)" >&2; exit 2; }
for b in "$OLD" "$NEW"; do
  [ -x "$b/bin/inklearn" ] || { echo "pair.sh: no $b/bin/inklearn (build it first)" >&2; exit 2; }
done
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
PY=/usr/bin/python3

run() {  # run CORE BUILD DIR: one timed study on one core; prints the wall seconds
  local start end
  start=$(date +%s.%N)
  taskset -c "$1" "$2/bin/inklearn" bench "$STUDY" --out "$3" --jobs 1 -q > "$3.log" 2>&1 ||
    { echo "pair.sh: $2/bin/inklearn bench failed (log: $3.log)" >&2; cat "$3.log" >&2; exit 1; }
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" 'BEGIN { printf "%.3f\n", e - s }'
}

for round in $(seq 1 "$ROUNDS"); do
  if [ $((round % 2)) = 1 ]; then old_core=0 new_core=1; else old_core=1 new_core=0; fi
  rm -rf "$OUT/old" "$OUT/new"
  sync
  run "$old_core" "$OLD" "$OUT/old" > "$OUT/old.wall" &
  old_pid=$!
  run "$new_core" "$NEW" "$OUT/new" > "$OUT/new.wall" &
  new_pid=$!
  wait "$old_pid"
  wait "$new_pid"
  "$PY" - "$OUT" "$round" >> "$OUT/rounds.jsonl" <<'PY'
import csv, json, sys
out, rnd = sys.argv[1], int(sys.argv[2])
def runs(d):
    return {r["variant"]: float(r["mean_s"]) for r in csv.DictReader(open(f"{out}/{d}/timings.csv")) if r["stage"] == "run"}
def metrics(d):
    return {(r["item"], r["variant"], r["seed"]): r["metrics"] for r in map(json.loads, open(f"{out}/{d}/runs.jsonl"))}
old_m, new_m = metrics("old"), metrics("new")
differ = sum(1 for k, m in old_m.items() for name, v in m.items() if new_m.get(k, {}).get(name) != v)
print(json.dumps({"bench": "study-pair", "round": rnd, "old_wall_s": float(open(f"{out}/old.wall").read()),
                  "new_wall_s": float(open(f"{out}/new.wall").read()), "old_run_s": runs("old"),
                  "new_run_s": runs("new"), "runs": len(old_m), "differing_metric_values": differ}))
PY
  tail -1 "$OUT/rounds.jsonl"
done
"$PY" - "$OUT/rounds.jsonl" <<'PY'
import json, statistics, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
wall = statistics.median(r["new_wall_s"] / r["old_wall_s"] for r in rows)
per_char = statistics.median(sum(r["new_run_s"].values()) / sum(r["old_run_s"].values()) for r in rows)
print(json.dumps({"bench": "study-pair-summary", "rounds": len(rows), "median_wall_ratio": round(wall, 4),
                  "median_item_runs_ratio": round(per_char, 4),
                  "differing_metric_values": max(r["differing_metric_values"] for r in rows)}))
PY
