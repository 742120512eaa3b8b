#!/usr/bin/env bash
# A single-node Slurm on localhost (slurmctld + slurmd from Debian's slurm-wlm, every state, spool,
# pid and log file in one temporary folder, stopped at the end), a small missions campaign
# submitted with `itmnav campaign submit` as a job array plus a dependent merge, and the merged
# result compared with one local `itmnav experiment missions` run (timings aside).
# Usage: slurm_campaign_test.sh ITMNAV_BINARY
# Exit 77 (ctest: skipped, with the reason printed) when Slurm is not installed or not root.
set -euo pipefail
itmnav="$(realpath "$1")"
for tool in slurmctld slurmd sbatch squeue sinfo; do
  if ! command -v "$tool" > /dev/null; then
    echo "SKIPPED: $tool not installed (scripts/install-deps.sh installs slurm-wlm)"; exit 77
  fi
done
if [[ $(id -u) -ne 0 ]]; then echo "SKIPPED: a local slurmd needs root here"; exit 77; fi

tmp="$(mktemp -d /tmp/itmnav-slurm.XXXXXX)"
chmod 755 "$tmp"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null || true; done
  if [[ "${KEEP_SLURM_TMP:-0}" != 1 ]]; then rm -rf "$tmp"; fi
}
trap cleanup EXIT

# Ports of our own, so that two runs (or a real cluster's daemons) do not collide.
port=$((20000 + (RANDOM % 2000) * 2))
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
cpus=$(nproc)
cat > "$tmp/slurm.conf" <<CONF
ClusterName=itmnavtest
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/none
CredType=cred/none
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
SchedulerParameters=batch_sched_delay=0
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/slurmctld.out" 2>&1 & pids+=($!)
slurmd -D -f "$SLURM_CONF" -N localhost > "$tmp/slurmd.out" 2>&1 & pids+=($!)
for _ in $(seq 60); do
  state="$(sinfo -h -o %T 2> /dev/null || true)"
  [[ "$state" == idle* ]] && break
  sleep 0.5
done
if [[ "$state" != idle* ]]; then
  echo "FAILED: the local Slurm node never came up (state '$state')"; tail -20 "$tmp"/slurm*.log "$tmp"/*.out; exit 1
fi
echo "slurm: node idle, SLURM_CONF=$SLURM_CONF"

exp=(--count 4 --seed 3 --min-distance 12)
"$itmnav" experiment missions "${exp[@]}" --out "$tmp/local.json" > "$tmp/local.txt" 2>&1
"$itmnav" campaign create --experiment missions "${exp[@]}" --out "$tmp/campaign"
"$itmnav" campaign submit "$tmp/campaign" --tasks 3 --time 00:20:00 | tee "$tmp/submit.txt"
jobs="$(/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['array_job'] + ',' + j['merge_job'])" "$tmp/campaign/slurm/jobs.json")"
# Poll (sbatch --wait returns late); a job gone from squeue has ended.
for _ in $(seq 600); do
  left="$(squeue -h -j "$jobs" 2> /dev/null | wc -l)"
  [[ "$left" == 0 ]] && break
  sleep 1
done
if [[ "$left" != 0 ]]; then echo "FAILED: jobs $jobs still queued after 600 s"; squeue; exit 1; fi
echo "slurm: jobs $jobs done"
for f in "$tmp"/campaign/logs/*.log; do echo "--- $f"; tail -5 "$f"; done
if [[ ! -f "$tmp/campaign/result.json" ]]; then echo "FAILED: the merge job wrote no result.json"; exit 1; fi
ran_on=$(grep -l "campaign run\|ran " "$tmp"/campaign/logs/task_*.log | wc -l)
if [[ "$ran_on" != 3 ]]; then echo "FAILED: expected 3 array task logs, found $ran_on"; exit 1; fi
/usr/bin/python3 - "$tmp/local.json" "$tmp/campaign/result.json" <<'PY'
import json, sys
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if "time" not in k}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
local, merged = (strip(json.load(open(p))) for p in sys.argv[1:3])
if local != merged:
    print("FAILED: the merged result differs from the local run's"); sys.exit(1)
print(f"slurm campaign: {merged['count']} missions merged from a 3-task job array; equal to the local run (timings aside)")
PY
