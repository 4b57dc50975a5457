#!/usr/bin/env bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Cluster round trip on a real single-node Slurm (dependencies.md §3.2): starts munged (or
# reuses a running one), slurmctld and slurmd on free ports in a scratch directory, submits
# the array + merge jobs that `vpfsim slurm` generates, waits for them, and compares the merged
# run byte for byte with a local run of the same seeds. Everything it started is torn down by
# a trap. It fails (never skips) when Slurm cannot run. Usage: slurm_roundtrip.sh VPFSIM
set -euo pipefail
vpfsim=$(readlink -f "$1")
scenario=${VPF_CLUSTER_SCENARIO:-narrow_passage}
seeds=${VPF_CLUSTER_SEEDS:-0:6}
set_args=(--set termination.t_max=30)

for tool in slurmctld slurmd sbatch squeue sinfo munged munge; do
  command -v "$tool" >/dev/null || { echo "cluster test: $tool missing (scripts/setup.sh installs slurm-wlm and munge)" >&2; exit 1; }
done
[[ $(id -u) -eq 0 ]] || { echo "cluster test: needs root (slurmd runs as root)" >&2; exit 1; }

S=$(mktemp -d /tmp/vpf-slurm.XXXXXX)
pids=()
cleanup() {
  if [[ -n "${SLURM_CONF:-}" ]]; then
    scancel --quiet --full --user=root 2>/dev/null || true
  fi
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for f in "$S"/run/*.pid; do [[ -f "$f" ]] && kill "$(cat "$f")" 2>/dev/null || true; done
  sleep 1
  rm -rf "$S"
}
trap cleanup EXIT

# munge: reuse a running daemon, else start one (the package's postinst made the key)
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'
}
ctl_port=$(free_port)
d_port=$(free_port)
host=$(hostname -s)
mkdir -p "$S"/{run,spool,state,log,work}
export SLURM_CONF=$S/slurm.conf
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$SLURM_CONF" <<CONF
ClusterName=vpfci
SlurmctldHost=$host
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
SlurmUser=root
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmctldPidFile=$S/run/slurmctld.pid
SlurmdPidFile=$S/run/slurmd.pid
SlurmdSpoolDir=$S/spool
StateSaveLocation=$S/state
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
sleep 1
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -Eq 'idle|mix|alloc' && break
  sleep 1
done
sinfo -h -o %t | grep -Eq 'idle|mix|alloc' || { echo "cluster test: node never became idle" >&2; cat "$S"/log/*.log >&2; exit 1; }

# the campaign: an array of 3 tasks plus the dependent merge
cd "$S/work"
"$vpfsim" slurm --scenario "$scenario" --seeds "$seeds" --tasks 3 --out "$S/work/campaign" \
  "${set_args[@]}" > driver.sh
bash driver.sh
# wait for both jobs to leave the queue
for _ in $(seq 600); do
  [[ -z "$(squeue -h -u root 2>/dev/null)" ]] && break
  sleep 1
done
[[ -z "$(squeue -h -u root)" ]] || { echo "cluster test: jobs still queued after 10 min" >&2; exit 1; }

# the local reference run
"$vpfsim" --scenario "$scenario" --seeds "$seeds" --jobs 2 --out "$S/work/local" --quiet \
  "${set_args[@]}" >/dev/null

status=0
for f in summary.csv robots.csv; do
  if ! cmp "$S/work/local/$f" "$S/work/campaign/$f"; then
    echo "cluster test: $f differs between the Slurm campaign and the local run" >&2
    status=1
  fi
done
if ! diff -r "$S/work/local/trajectories" "$S/work/campaign/trajectories" >/dev/null; then
  echo "cluster test: trajectories differ" >&2
  status=1
fi
[[ $status -eq 0 ]] || { cat "$S"/work/campaign/logs/*.log >&2 || true; exit 1; }
echo "cluster test: Slurm array + merge identical to the local run ($(wc -l < "$S/work/local/summary.csv") lines)"
