#!/usr/bin/env bash
# A private single-node Slurm cluster for the tests: munged, slurmctld and slurmd with every file
# (config, state, spool, logs, pid files, munge key and socket) under one folder, ports of its
# own, no systemd; stopped by the PIDs in its pid files.
#   tests/slurm/cluster.sh start DIR   starts it; prints "export SLURM_CONF=DIR/slurm.conf"
#   tests/slurm/cluster.sh stop DIR    cancels its jobs, stops the daemons, removes DIR
# Needs root (slurmd runs jobs as their users) and the Debian packages slurmctld slurmd
# slurm-client munge. Exit 3 with a message when the cluster cannot start here.
set -euo pipefail
cmd=${1:-}
dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

stop_pidfile() {  # TERM the daemon in pid file $1 and wait up to 10 s for it to exit
  local f=$1 pid
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
}

if [ "$cmd" = stop ]; then
  [ -d "$dir" ] || exit 0
  if [ -f "$dir/slurm.conf" ]; then
    SLURM_CONF=$dir/slurm.conf scancel --full --user="$(id -un)" 2>/dev/null || true
  fi
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  stop_pidfile "$dir/munge/munged.pid"
  rm -rf "$dir"
  exit 0
fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

missing=""
for p in slurmctld slurmd sbatch squeue scontrol sinfo munged mungekey runuser; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || missing="$missing $p"
done
[ -z "$missing" ] || { echo "cluster.sh: cannot start a Slurm cluster: missing$missing (Debian: slurmctld slurmd slurm-client munge)" >&2; exit 3; }
[ "$(id -u)" = 0 ] || { echo "cluster.sh: cannot start a Slurm cluster: slurmd must run as root" >&2; exit 3; }
id munge >/dev/null 2>&1 || { echo "cluster.sh: cannot start a Slurm cluster: no user 'munge'" >&2; exit 3; }
PATH=$PATH:/usr/sbin

rm -rf "$dir"
mkdir -p "$dir/state" "$dir/spool" "$dir/munge" "$dir/munge-socket"
dir=$(cd "$dir" && pwd)
chmod 755 "$dir"

# Two free TCP ports next to each other, picked at random so that clusters of different test runs
# never meet.
port_free() { ! ss -Htln "sport = :$1" 2>/dev/null | grep -q .; }
for _ in $(seq 50); do
  ctl=$(( 20000 + RANDOM % 20000 ))
  port_free "$ctl" && port_free $((ctl + 1)) && break
done
cpus=$(nproc)

# munge: a key and a daemon of our own, as user munge.
chown munge:munge "$dir/munge" "$dir/munge-socket"
chmod 700 "$dir/munge"
chmod 755 "$dir/munge-socket"  # munged wants its socket's folder open to every client
runuser -u munge -- mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
runuser -u munge -- munged --socket="$dir/munge-socket/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"

cat > "$dir/slurm.conf" <<CONF
ClusterName=inklearn-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctl
SlurmdPort=$((ctl + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge-socket/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
NodeName=localhost CPUs=$cpus Boards=1 SocketsPerBoard=1 CoresPerSocket=$cpus ThreadsPerCore=1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf

fail() {
  echo "cluster.sh: cannot start a Slurm cluster: $1" >&2
  for log in "$dir/munge/munged.log" "$dir/slurmctld.log" "$dir/slurmd.log"; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 5 "$log" >&2; }
  done
  "$0" stop "$dir"
  exit 3
}
[ -S "$dir/munge-socket/munge.socket" ] || fail "munged did not start"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N localhost || fail "slurmd did not start"
for _ in $(seq 150); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  [ "$state" = idle ] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
  sleep 0.1
done
fail "the node did not become idle in 15 s (state '${state:-none}')"
