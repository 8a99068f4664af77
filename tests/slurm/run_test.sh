#!/usr/bin/env bash
# run_test.sh WORK COMMAND...: starts a private Slurm cluster in WORK/cluster (cluster.sh), runs
# COMMAND with SLURM_CONF pointing at it, and stops the cluster whatever happens.
set -uo pipefail
work=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
if ! conf=$("$here/cluster.sh" start "$work/cluster" 2>"$work/cluster-start.log"); then
  echo "E2E-SKIP: no private Slurm cluster here: $(head -n 1 "$work/cluster-start.log")"
  exit 0
fi
trap '"$here/cluster.sh" stop "$work/cluster"' EXIT
eval "$conf"
"$@"
