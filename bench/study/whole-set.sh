#!/usr/bin/env bash
# The whole-set study (configs/table2-all.json: every character of the installed hanzi-writer-data
# x GMM / GMM+DA / FGMM+DA, light outputs) or a systematic sample of it: every EVERY-th character in
# the package's order (EVERY=1 is the whole set, 9 574 characters = 28 722 runs). Runs it with
# `inklearn bench --jobs JOBS` into a fresh temporary folder and prints one JSON line: characters,
# runs, failures, wall seconds, the wall time scaled to the whole package, and per variant the
# mean seconds per run of each stage (from timings.csv). bench/study/README.md has the figures.
#
# Usage: bench/study/whole-set.sh BUILD_DIR [EVERY] [JOBS]   (needs scripts/setup-hanzi.sh)
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/study/whole-set.sh BUILD_DIR [EVERY] [JOBS]}" && pwd)
EVERY=${2:-20}
JOBS=${3:-2}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DATA=${INKLEARN_HANZI_DIR:-$HOME/.cache/inklearn/hanzi-writer-data}
[ -d "$DATA" ] || { echo "whole-set.sh: no hanzi-writer-data at $DATA (run scripts/setup-hanzi.sh)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
PY=/usr/bin/python3
"$PY" - "$ROOT/configs/table2-all.json" "$DATA" "$EVERY" "$OUT/study.json" <<'PY'
import json, os, sys
study_file, data, every, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
study = json.load(open(study_file))
chars = sorted(f[:-5] for f in os.listdir(data) if f.endswith(".json") and len(f[:-5]) == 1)
study["items"] = chars[::every] if every > 1 else "all"
study["base"] = os.path.join(os.path.dirname(os.path.abspath(study_file)), study["base"])
study["data"] = data
study["figures"] = {"box_plots": True}  # the grid: the first four items (the listed ones may be left out)
json.dump(study, open(out, "w"), ensure_ascii=False)
PY
start=$(date +%s.%N)
"$BUILD/bin/inklearn" bench "$OUT/study.json" --out "$OUT/study" --jobs "$JOBS" -q > "$OUT/stdout"
end=$(date +%s.%N)
"$PY" - "$OUT" "$DATA" "$EVERY" "$JOBS" "$start" "$end" <<'PY'
import csv, json, os, sys
out, data, every, jobs, start, end = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
rows = [json.loads(line) for line in open(f"{out}/study/runs.jsonl")]
total = sum(1 for f in os.listdir(data) if f.endswith(".json") and len(f[:-5]) == 1)
items = len({r["item"] for r in rows})
stages = {}
for r in csv.DictReader(open(f"{out}/study/timings.csv")):
    stages.setdefault(r["variant"], {})[r["stage"]] = round(float(r["mean_s"]), 5)
wall = end - start
print(json.dumps({"bench": "study-whole-set", "every": every, "jobs": jobs, "characters": items, "runs": len(rows),
                  "failed": sum(r["status"] == "failed" for r in rows), "wall_s": round(wall, 2),
                  "whole_set_wall_s": round(wall * total / max(items, 1), 1), "package_characters": total,
                  "stages": stages}, ensure_ascii=False))
PY
