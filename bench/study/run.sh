#!/usr/bin/env bash
# Study benchmark: the wall time of a whole `inklearn bench` study (default: configs/table2-60.json,
# 60 characters x 3 variants) with --jobs 2 into a fresh folder, and the mean time per stage from
# its timings.csv. Prints one JSON line {"bench": "study", "study", "jobs", "runs", "failed",
# "wall_s", "runs_s", "overhead", "stages": {stage: mean seconds per run}}: runs_s is the sum of the
# runs' own seconds (each row's "seconds", measured inside its worker), overhead is
# wall_s / (runs_s / jobs) - 1, what the study adds to its runs (plan, plugin loading, workers,
# runs.jsonl, summary and figures, and any waiting at the end for the last worker); fixed_s is the
# time of the parts that do not grow with the runs (plan, plugins, summary, figures: a --resume of
# the finished folder), per_run_overhead what is left per run, as a fraction of the runs' seconds:
# ((wall_s - fixed_s) * jobs - runs_s) / runs_s (workers, sockets, markers, runs.jsonl, the tail)
# (bench/study/README.md has the figures).
#
# Usage: bench/study/run.sh BUILD_DIR [STUDY.json] [JOBS]   (BUILD_DIR holds bin/inklearn and the plugins)
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/study/run.sh BUILD_DIR [STUDY.json] [JOBS]}" && pwd)
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
STUDY=${2:-$ROOT/configs/table2-60.json}
JOBS=${3:-2}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
start=$(date +%s.%N)
"$BUILD/bin/inklearn" bench "$STUDY" --out "$OUT/study" --jobs "$JOBS" -q > "$OUT/stdout"
end=$(date +%s.%N)
# The study's fixed costs alone: --resume on the finished folder checks the plan, loads the
# plugins and writes the summary and figures again, with no run left to do.
"$BUILD/bin/inklearn" bench "$STUDY" --out "$OUT/study" --jobs "$JOBS" --resume -q > /dev/null
fixed_end=$(date +%s.%N)
python3 - "$OUT" "$STUDY" "$JOBS" "$start" "$end" "$fixed_end" <<'PY'
import csv, json, sys
out, study, jobs, start, end, fixed_end = sys.argv[1], sys.argv[2], int(sys.argv[3]), *map(float, sys.argv[4:7])
fixed = fixed_end - end
rows = [json.loads(line) for line in open(f"{out}/study/runs.jsonl")]
stages = {}
for r in csv.DictReader(open(f"{out}/study/timings.csv")):
    stages.setdefault(r["stage"], []).append(float(r["mean_s"]))
runs_s = sum(r["seconds"] for r in rows)
print(json.dumps({"bench": "study", "study": study, "jobs": jobs, "runs": len(rows),
                  "failed": sum(r["status"] == "failed" for r in rows), "wall_s": round(end - start, 3),
                  "runs_s": round(runs_s, 3), "overhead": round((end - start) / (runs_s / jobs) - 1, 4),
                  "fixed_s": round(fixed, 3),
                  "per_run_overhead": round(((end - start - fixed) * jobs - runs_s) / runs_s, 4),
                  "stages": {k: round(sum(v) / len(v), 5) for k, v in sorted(stages.items())}}))
PY
