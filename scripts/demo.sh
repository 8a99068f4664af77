#!/usr/bin/env bash
# The default demo on a fresh Debian 12 machine: installs the Debian packages, builds, and runs
# the default pipeline config into results/demo (override: scripts/demo.sh CONFIG OUT_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$root/configs/default.json}
out=${2:-$root/results/demo}
bash "$root/scripts/setup-deps.sh"
bash "$root/scripts/build.sh" --target inklearn_app
"$root/build/bin/inklearn" run "$config" --out "$out" --force
echo "demo: results in $out"
