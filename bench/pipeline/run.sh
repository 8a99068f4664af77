#!/usr/bin/env bash
# Character-pipeline benchmarks against a build tree: bench/pipeline/run.sh BUILD_DIR [REPS]
#  1. per-stage times on 水 (character_bench, pinned to core $CORE, default 0) for the paper's three variants:
#     configs/default.json (FGMM+DA), configs/water-gmm-da.json (GMM+DA), configs/water-gmm.json (GMM);
#  2. the 60 characters of configs/table2-60.json (character_sweep) with every metric for the same
#     three variants, the medians, and the share of characters where FGMM+DA >= GMM+DA.
# JSON lines on stdout (bench/pipeline/README.md has the figures); the sweeps' per-character lines
# go to $OUT (default: a temporary folder).
set -euo pipefail
build=$(cd "${1:?usage: bench/pipeline/run.sh BUILD_DIR [REPS]}" && pwd)
reps=${2:-20}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=${OUT:-$(mktemp -d)}
for exe in character_bench character_sweep; do
  if [[ ! -x $build/bin/$exe ]]; then
    echo "bench/pipeline/run.sh: $build/bin/$exe not found; build it with: cmake --build $build --target $exe" >&2
    exit 1
  fi
done
for config in default water-gmm-da water-gmm; do
  taskset -c "${CORE:-0}" "$build/bin/character_bench" "$root/configs/$config.json" --reps "$reps"
done
status=0
for config in default water-gmm-da water-gmm; do
  "$build/bin/character_sweep" "$root/configs/$config.json" --set /outputs/figures=false > "$out/$config.jsonl" || status=$?
  if [[ $status == 77 ]]; then echo "bench/pipeline/run.sh: hanzi-writer-data is not installed (scripts/setup-hanzi.sh); the 60-character sweeps are skipped" >&2; exit 0; fi
  tail -n 1 "$out/$config.jsonl"
done
python3 - "$out" <<'PY'
import json, sys
def load(name):
    rows = [json.loads(l) for l in open(f"{sys.argv[1]}/{name}.jsonl")]
    return {r["char"]: r for r in rows if r["task"] == "character" and "metrics" in r}
f, g = load("default"), load("water-gmm-da")
common = sorted(set(f) & set(g))
share = {m: sum(f[c]["metrics"][m] >= g[c]["metrics"][m] for c in common) / len(common) for m in ("psnr", "ssim")}
print(json.dumps({"task": "pairs", "a": "default (FGMM+DA)", "b": "water-gmm-da (GMM+DA)", "characters": len(common),
                  "share_a_at_least_b": share}))
PY
exit $status
