#!/usr/bin/env bash
# What --slurm costs against --jobs on one machine: starts the private single-node cluster of the
# tests (tests/slurm/cluster.sh: munge + slurmctld + slurmd under a temporary folder, its own
# ports), lets one trivial job through it (a controller that has just started takes about 2 s
# longer to schedule its first job, which a cluster that has been up for days does not), then runs
# STUDY (default configs/table2-60.json) REPS times (default 2) with `--slurm --cpus-per-task C`
# and with `--jobs J` (C = J = the machine's cores), the two taking turns going first, checks
# that the two give the same per-run metrics and summary.md, stops the cluster and prints one
# JSON line: the median wall times, the extra share of --slurm, Slurm's own queue wait (from the
# manifest, written just before sbatch, to the first task's log, which slurmstepd creates as the
# task starts: the controller starts batch jobs on its once-a-second background pass, so this is
# 0-1 s) and the extra share without that wait. Needs root and the Debian packages slurmctld slurmd slurm-client munge.
#
# Usage: bench/study/slurm.sh BUILD_DIR [STUDY.json] [RUNS_PER_TASK] [REPS]
set -euo pipefail
BUILD=$(cd "${1:?usage: bench/study/slurm.sh BUILD_DIR [STUDY.json] [RUNS_PER_TASK] [REPS]}" && pwd)
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
STUDY=${2:-$ROOT/configs/table2-60.json}
PER_TASK=${3:-}
REPS=${4:-2}
CORES=$(nproc)
OUT=$(mktemp -d)
chmod 755 "$OUT"  # the munge user must reach the cluster folder inside it
cleanup() { bash "$ROOT/tests/slurm/cluster.sh" stop "$OUT/cluster" >/dev/null 2>&1 || true; rm -rf "$OUT"; }
trap cleanup EXIT
eval "$(bash "$ROOT/tests/slurm/cluster.sh" start "$OUT/cluster")"
packing=()
[ -n "$PER_TASK" ] && packing=(--runs-per-task "$PER_TASK")
sbatch --wait --quiet --output=/dev/null --wrap true
# Each run starts on a settled file system (its previous output deleted and synced: the first run
# after deleting a study's ~2 000 files ran 0.2-1 s slower), and the two modes take turns going
# first, so that neither pays for the other.
timed() {  # timed MODE: runs the study in that mode into $OUT/MODE, prints its wall seconds
  rm -rf "${OUT:?}/$1"
  sync
  local t0 t1
  t0=$(date +%s.%N)
  if [ "$1" = slurm ]; then
    "$BUILD/bin/inklearn" bench "$STUDY" --out "$OUT/slurm" --slurm --cpus-per-task "$CORES" "${packing[@]}" -q > "$OUT/slurm.out"
  else
    "$BUILD/bin/inklearn" bench "$STUDY" --out "$OUT/jobs" --jobs "$CORES" -q > "$OUT/jobs.out"
  fi
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}
times=()
for rep in $(seq "$REPS"); do
  if [ $((rep % 2)) = 1 ]; then
    s=$(timed slurm); j=$(timed jobs)
  else
    j=$(timed jobs); s=$(timed slurm)
  fi
  # Slurm's own wait: from the manifest (written just before sbatch) to the first task's log,
  # which slurmstepd creates as it starts the task (its birth time; 0 where the file system keeps none).
  logs=("$OUT"/slurm/slurm/logs/*_0.out)
  queued=$(stat -c %.9W "${logs[0]}" 2>/dev/null || echo 0),$(stat -c %.9Y "$OUT"/slurm/slurm/submission-1.json)
  times+=("$s,$j,$queued")
done
/usr/bin/python3 - "$OUT" "$STUDY" "$CORES" "${times[@]}" <<'PY'
import json, statistics, sys
out, study, cores = sys.argv[1], sys.argv[2], int(sys.argv[3])
reps = [tuple(map(float, t.split(","))) for t in sys.argv[4:]]
waits = [born - manifest for *_, born, manifest in reps if born > 0]
def metrics(d):
    rows = [json.loads(l) for l in open(f"{out}/{d}/runs.jsonl")]
    return {(r["item"], r["variant"], r["seed"]): r.get("metrics") for r in rows}, len(rows)
ms, ns = metrics("slurm")
mj, nj = metrics("jobs")
same_summary = open(f"{out}/slurm/summary.md").read() == open(f"{out}/jobs/summary.md").read()
slurm = [r[0] for r in reps]
jobs = [r[1] for r in reps]
slurm_s, jobs_s = statistics.median(slurm), statistics.median(jobs)
print(json.dumps({"bench": "study-slurm", "study": study, "cores": cores, "runs": ns, "reps": len(reps),
                  "slurm_wall_s": round(slurm_s, 2), "jobs_wall_s": round(jobs_s, 2),
                  "slurm_all_s": [round(x, 2) for x in slurm], "jobs_all_s": [round(x, 2) for x in jobs],
                  "slurm_extra": round(slurm_s / jobs_s - 1, 4),
                  "slurm_queue_wait_s": round(statistics.median(waits), 3) if waits else None,
                  "slurm_extra_without_queue_wait": (round(statistics.median(
                      [(s - w) / j - 1 for s, w, j in zip(slurm, waits, jobs)]), 4) if len(waits) == len(reps) else None),
                  "same_metrics": ms == mj and ns == nj,
                  "same_summary": same_summary}))
PY
