#!/usr/bin/env bash
# The executor benchmark against a build tree: bench/robot/run.sh BUILD_DIR [REPS]
# 水 written by the simulated arm (configs/water-robot.json), pinned to core $CORE (default 0).
set -euo pipefail
build=$(cd "${1:?usage: bench/robot/run.sh BUILD_DIR [REPS]}" && pwd)
reps=${2:-10}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ ! -x $build/bin/robot_bench ]]; then
  echo "bench/robot/run.sh: $build/bin/robot_bench not found (built only with MuJoCo); cmake --build $build --target robot_bench" >&2
  exit 1
fi
taskset -c "${CORE:-0}" "$build/bin/robot_bench" "$root/configs/water-robot.json" --reps "$reps"
