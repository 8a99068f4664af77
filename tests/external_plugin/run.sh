#!/usr/bin/env bash
# End-to-end: build the example plugin outside the tree against the exported inklearn package,
# drop it into a folder on INKLEARN_PLUGIN_PATH and use it from the unchanged inklearn binary.
set -euo pipefail
build_dir=${1:?usage: run.sh INKLEARN_BUILD_DIR INKLEARN_EXE}
inklearn=${2:?usage: run.sh INKLEARN_BUILD_DIR INKLEARN_EXE}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$here/kmeans" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -Dinklearn_DIR="$build_dir/core" >"$work/cmake.log" 2>&1 \
  || { cat "$work/cmake.log"; exit 1; }
cmake --build "$work/build" -j2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
mkdir -p "$work/plugins"
cp "$work/build/inklearn_plugin_kmeans.so" "$work/plugins/"
export INKLEARN_PLUGIN_PATH="$work/plugins"
"$inklearn" plugins --json >"$work/plugins.json"
python3 - "$work/plugins.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
plugins = doc["plugins"] if isinstance(doc, dict) else doc
ids = [p["id"] for p in plugins]
assert "kmeans" in ids, f"kmeans not listed: {ids}"
print("listed:", ids)
PY
python3 - "$work/points.csv" <<'PY'
import random, sys
random.seed(3)
with open(sys.argv[1], "w") as f:
    f.write("x,y\n")
    for cx, cy in ((0, 0), (20, 5)):
        for _ in range(200):
            f.write(f"{random.gauss(cx, 1):.6f},{random.gauss(cy, 1):.6f}\n")
PY
"$inklearn" fit --plugin kmeans --data "$work/points.csv" --param components=2 --out "$work/fit"
python3 - "$work/fit/mixture.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
mix = doc.get("mixture", doc)
means = sorted(tuple(round(v) for v in c["mean"]) for c in mix["components"])
assert means == [(0, 0), (20, 5)], means
print("fitted means:", means)
PY
echo "external plugin: ok"
