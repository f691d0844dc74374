#!/usr/bin/env bash
# Runs `dor clean` on a real, single-node Slurm: starts munged, slurmctld and slurmd for this
# host only (in a temporary folder, on free ports), submits scripts/slurm/submit.sh with 4
# shards over a generated 40-scan sequence, and checks that the map, the labels and the static
# scans equal those of a local run. Stops everything it started. Exits 77 (skipped) with the
# reason where Slurm cannot start.
#   tests/slurm/slurm_clean_test.sh DOR_BINARY REPO_ROOT
set -euo pipefail

dor=$(realpath "$1")
root=$(realpath "$2")
skip() {
  echo "SKIPPED: $*"
  exit 77
}
fail() {
  echo "FAILED: $*"
  exit 1
}

for tool in munged munge slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" > /dev/null || skip "$tool is not installed (scripts/dor.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs; run the tests as root (as CI does)"

work=$(mktemp -d /tmp/dor-slurm.XXXXXX)
chmod 755 "$work"
export SLURM_CONF=$work/slurm.conf

stop() {
  set +e
  if [ -f "$work/slurmctld.pid" ]; then scontrol shutdown > /dev/null 2>&1; fi
  for pidfile in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munge/munged.pid; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill "$pid" 2> /dev/null
  done
  rm -rf "$work"
}
trap stop EXIT
trap 'exit 1' INT TERM

# A TCP port nothing on this host listens on.
free_port() {
  local port
  for _ in $(seq 100); do
    port=$((20000 + RANDOM % 40000))
    if ! (exec 3<> "/dev/tcp/127.0.0.1/$port") 2> /dev/null; then
      echo "$port"
      return
    fi
  done
  skip "no free TCP port found for slurmctld and slurmd"
}

mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 700 "$work/munge"
head -c 1024 /dev/urandom > "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" ||
  skip "munged did not start: $(tail -3 "$work/log/munged.log" 2> /dev/null)"
munge --socket="$work/munge/socket" --no-input > /dev/null || skip "munge cannot reach munged"

ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$(free_port)
cat > "$SLURM_CONF" << EOF
ClusterName=dortest$$
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=dornode NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=dor Nodes=dornode Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -i || skip "slurmctld did not start: $(tail -3 "$work/log/slurmctld.log" 2> /dev/null)"
slurmd -N dornode || skip "slurmd did not start: $(tail -3 "$work/log/slurmd.log" 2> /dev/null)"
state=
for _ in $(seq 60); do
  state=$(sinfo -h -n dornode -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || skip "the Slurm node did not come up (state '$state'): $(tail -3 "$work/log/slurmd.log")"
echo "== Slurm is up: slurmctld on port $ctld_port, slurmd on $slurmd_port, $(nproc) CPUs"

"$dor" demo --frames 40 --points-scale 0.25 --out "$work/seq" > /dev/null
echo "== local run"
"$dor" clean --kitti "$work/seq" --out "$work/local" 2> "$work/local.log" | tail -2

echo "== 4 shards on Slurm"
cd "$work"
DOR=$dor "$root/scripts/slurm/submit.sh" 4 --kitti seq --out cluster
merge_job=$(squeue -h -n dor-merge -o %i)
[ -n "$merge_job" ] || fail "no merge job queued"
for _ in $(seq 600); do
  job=$(scontrol show job "$merge_job" -o)
  state=$(sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' <<< "$job")
  [ "$state" = COMPLETED ] && break
  if [[ $state =~ FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY || $job == *DependencyNeverSatisfied* ]]; then
    tail -n 5 "$work"/dor-clean-*.out "$work"/dor-merge-*.out 2> /dev/null
    fail "merge job $merge_job did not run to completion ($state)"
  fi
  sleep 1
done
[ "$state" = COMPLETED ] || fail "merge job $merge_job still $state after 10 minutes"
tail -1 "$work"/dor-merge-*.out

# Each shard cleaned its own scans: task K's log names scans K, K+4, ...
grep -q "scan 000001 cleaned" "$work"/dor-clean-*_1.out || fail "task 1 did not clean scan 1"
for file in map.pcd dynamic_map.pcd; do
  cmp "$work/local/$file" "$work/cluster/$file" || fail "$file differs from the local run"
done
for dir in labels velodyne; do
  diff -r -q "$work/local/$dir" "$work/cluster/$dir" || fail "$dir/ differs from the local run"
done
[ "$(ls "$work/cluster/labels" | wc -l)" -eq 40 ] || fail "not 40 label files"
echo "== the cluster's map, labels and scans equal the local run's"
echo "1 passed, 0 failed"
