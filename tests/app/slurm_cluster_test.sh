#!/bin/bash
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# Slurm round trip of vpfsim (issue #6): starts a real single-node Slurm (slurmctld + slurmd,
# munge; recipe of dependencies.md §3.2) in a scratch directory on free ports, reusing a running
# munged, submits the script `vpfsim slurm` prints (a job array plus a dependent merge job),
# waits, and compares the merged run with a local run byte for byte. Everything it started is
# torn down by a trap. It FAILS (never skips) when it cannot run: it needs root.
#
# usage: slurm_cluster_test.sh VPFSIM_EXE
set -euo pipefail

VPFSIM=${1:?usage: slurm_cluster_test.sh VPFSIM_EXE}
fail() { echo "FAIL: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || fail "needs root (munged runs as munge, slurmd as root)"
for t in slurmctld slurmd sbatch squeue sinfo munge unmunge munged; do
  command -v "$t" >/dev/null || fail "$t not installed (apt-get install slurm-wlm munge)"
done

S=$(mktemp -d /tmp/vpfsim-slurm.XXXXXX)
STARTED_MUNGED=""
cleanup() {
  set +e
  for f in "$S/run/slurmd.pid" "$S/run/slurmctld.pid"; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  for f in "$S/run/slurmd.pid" "$S/run/slurmctld.pid"; do
    [ -f "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  if [ -n "$STARTED_MUNGED" ] && [ -f /run/munge/munged.pid ]; then
    kill "$(cat /run/munge/munged.pid)" 2>/dev/null
  fi
  if [ -z "${KEEP:-}" ]; then rm -rf "$S"; else echo "kept $S"; fi
}
trap cleanup EXIT

# munge: reuse a running munged, else start one
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || fail "/etc/munge/munge.key missing"
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  STARTED_MUNGED=1
  sleep 1
  munge -n | unmunge >/dev/null || fail "munged does not work"
fi

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
HOST=$(hostname -s)
MEM=$(awk '/MemTotal/ {print int($2/1024/2)}' /proc/meminfo)
mkdir -p "$S"/{run,spool,state,log}
export SLURM_CONF=$S/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=vpfsimci$$
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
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
NodeName=$HOST CPUs=$(nproc) RealMemory=$MEM State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
sleep 2
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { cat "$S"/log/*.log >&2; fail "node not idle after 60 s"; }

# the same campaign locally and on the cluster
ARGS=(--scenario narrow_passage --seeds 0:7 --set termination.t_max=25)
"$VPFSIM" "${ARGS[@]}" --jobs 2 --quiet --out "$S/local" || fail "local run failed"
"$VPFSIM" slurm "${ARGS[@]}" --tasks 3 --out "$S/campaign" >"$S/submit.sh" || fail "vpfsim slurm"
grep -q -- '--array=0-2' "$S/submit.sh" || fail "no 3-task array in the script"
SUBMIT_OUT=$(bash "$S/submit.sh") || fail "submitting failed: $SUBMIT_OUT"
echo "$SUBMIT_OUT"
MERGE_JOB=$(echo "$SUBMIT_OUT" | sed -n 's/.*merge job \([0-9]*\).*/\1/p')
[ -n "$MERGE_JOB" ] || fail "no merge job id in: $SUBMIT_OUT"
for _ in $(seq 300); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h)" ] || { squeue; fail "jobs still queued after 300 s"; }
for f in "$S"/campaign/logs/*.log; do echo "== $f"; cat "$f"; done

# three shards, each with its strided part, and the merged run equal to the local one
[ "$(ls -d "$S"/campaign/shards/* | wc -l)" = 3 ] || fail "expected 3 shard directories"
[ -f "$S/campaign/summary.csv" ] || fail "the merge job wrote no summary.csv"
grep -q '"status": "complete"' "$S/campaign/manifest.json" || fail "merged manifest not complete"
for f in summary.csv robots.csv; do
  cmp "$S/local/$f" "$S/campaign/$f" || fail "$f differs from the local run"
done
diff -r "$S/local/trajectories" "$S/campaign/trajectories" >/dev/null || fail "trajectories differ"
for f in "$S"/local/seeds/*.csv; do
  cmp "$f" "$S/campaign/seeds/$(basename "$f")" || fail "$(basename "$f") differs"
done
echo "PASS: Slurm array + merge gives the same bytes as the local run"
