#!/usr/bin/env bash
# Study benchmark: the wall time of a whole `inklearn bench` study (default: configs/table2-60.json,
# 60 characters x 3 variants) with --jobs 2 into a fresh folder, and the mean time per stage from
# its timings.csv. Prints one JSON line {"bench": "study", "study", "jobs", "runs", "failed",
# "wall_s", "stages": {stage: mean seconds per run}} (bench/study/README.md has the figures).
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
python3 - "$OUT" "$STUDY" "$JOBS" "$start" "$end" <<'PY'
import csv, json, sys
out, study, jobs, start, end = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
rows = [json.loads(line) for line in open(f"{out}/study/runs.jsonl")]
stages = {}
for r in csv.DictReader(open(f"{out}/study/timings.csv")):
    stages.setdefault(r["stage"], []).append(float(r["mean_s"]))
print(json.dumps({"bench": "study", "study": study, "jobs": jobs, "runs": len(rows),
                  "failed": sum(r["status"] == "failed" for r in rows), "wall_s": round(end - start, 3),
                  "stages": {k: round(sum(v) / len(v), 5) for k, v in sorted(stages.items())}}))
PY
