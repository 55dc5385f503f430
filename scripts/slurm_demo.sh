#!/usr/bin/env bash
# A real Slurm run of a tiny calibration batch on a one-node cluster on localhost:
#   1. installs Debian's slurm-wlm and munge if missing (apt-get; needs root or sudo),
#   2. starts munged (with a generated key if there is none) and, from a configuration
#      written under the work directory (SLURM_CONF; /etc/slurm is not touched), slurmctld
#      and slurmd for this host,
#   3. checks the cluster with a one-line job, plans a tiny sweep with
#      `smear calibrate plan`, submits its submit.sbatch with `sbatch --wait`,
#   4. fits the results with `smear calibrate fit` (calibration.json + fig4.png),
#   5. stops the daemons it started.
#
#   bash scripts/slurm_demo.sh [--base-case FILE | --preset NAME] [--phi-clay "[5, 15, 25]"]
#                              [--work DIR] [--smear PATH] [--keep] [--timeout SECONDS]
# The default base case is data/calibration/default-base-case.json (the tiny preset with the
# paper's 42 cm of throw, ~1 min per run on one core): with the tiny preset's own 5 cm of
# throw the beds still touch (throw < Tc) and no smear can be measured.
# Output: DIR/calibration.json, DIR/fig4.png, DIR/batch/ (logs in DIR/batch/logs/),
# daemon logs in DIR/slurm/. Exit status 0 only if every array task wrote its result and
# the fit succeeded.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)

PRESET=""
BASE_CASE=$REPO/data/calibration/default-base-case.json
WORK=/tmp/smear-slurm-demo
SMEAR=""
KEEP=0
TIMEOUT=1800
PHI_CLAY="[5, 15, 25]"
while (($#)); do
  case "$1" in
    --preset) PRESET=$2; BASE_CASE=""; shift 2 ;;
    --base-case) BASE_CASE=$(readlink -f "$2"); PRESET=""; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --smear) SMEAR=$2; shift 2 ;;
    --keep) KEEP=1; shift ;;
    --timeout) TIMEOUT=$2; shift 2 ;;
    --phi-clay) PHI_CLAY=$2; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "slurm_demo: unknown option $1" >&2; exit 2 ;;
  esac
done
log() { echo "slurm_demo: $*" >&2; }
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

# 1. Packages.
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  log "installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The smear binary.
if [ -z "$SMEAR" ]; then
  for c in build/cli/smear build-calibrate/cli/smear; do
    [ -x "$c" ] && { SMEAR=$REPO/$c; break; }
  done
fi
[ -n "$SMEAR" ] && [ -x "$SMEAR" ] || { log "no smear binary (build it with scripts/setup.sh, or pass --smear)"; exit 1; }
SMEAR=$(readlink -f "$SMEAR")
log "smear: $SMEAR"

rm -rf "$WORK"
mkdir -p "$WORK/slurm/state" "$WORK/slurm/spool"
WORK=$(readlink -f "$WORK")
STARTED=()
cleanup() {
  if [ "$KEEP" -eq 0 ]; then
    for pidfile in "${STARTED[@]}"; do
      [ -f "$pidfile" ] && $SUDO kill "$(cat "$pidfile")" 2>/dev/null || true
    done
  elif ((${#STARTED[@]})); then
    log "--keep: daemons left running (pid files: ${STARTED[*]}); SLURM_CONF=$WORK/slurm/slurm.conf"
  fi
}
trap cleanup EXIT

# 2a. munge: a key, and munged unless one already answers.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  if [ ! -s /etc/munge/munge.key ]; then
    log "creating /etc/munge/munge.key"
    $SUDO mkdir -p /etc/munge
    $SUDO dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    $SUDO chown munge:munge /etc/munge/munge.key
    $SUDO chmod 400 /etc/munge/munge.key
  fi
  $SUDO mkdir -p /run/munge /var/log/munge /var/lib/munge
  $SUDO chown munge:munge /run/munge /var/log/munge /var/lib/munge
  $SUDO runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid
  STARTED+=(/run/munge/munged.pid)
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.2; done
fi
munge -n | unmunge >/dev/null || { log "munge does not work"; exit 1; }
log "munge: ok"

# 2b. A one-node cluster on this host.
HOST=$(hostname -s)
CPUS=$(nproc)
MEM_MB=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10))
export SLURM_CONF=$WORK/slurm/slurm.conf
cat > "$SLURM_CONF" <<CONF
# Written by scripts/slurm_demo.sh: a one-node cluster on localhost.
ClusterName=smeardemo
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$WORK/slurm/state
SlurmdSpoolDir=$WORK/slurm/spool
SlurmctldPidFile=$WORK/slurm/slurmctld.pid
SlurmdPidFile=$WORK/slurm/slurmd.pid
SlurmctldLogFile=$WORK/slurm/slurmctld.log
SlurmdLogFile=$WORK/slurm/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=demo Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
$SUDO slurmctld -f "$SLURM_CONF"
STARTED+=("$WORK/slurm/slurmctld.pid")
$SUDO slurmd -f "$SLURM_CONF"
STARTED+=("$WORK/slurm/slurmd.pid")
for _ in $(seq 60); do
  state=$(sinfo -h -N -o '%t' 2>/dev/null | head -1 || true)
  case "$state" in idle*|mix*|alloc*) break ;; esac
  sleep 1
done
sinfo >&2
case "$state" in idle*|mix*|alloc*) ;; *) log "node did not come up (state '$state'); see $WORK/slurm/*.log"; exit 1 ;; esac

# 3a. The cluster runs a job.
srun_out=$(sbatch --wait --parsable -o "$WORK/slurm/hello.out" --wrap 'echo hello from $(hostname) job $SLURM_JOB_ID')
log "test job $srun_out: $(cat "$WORK/slurm/hello.out")"

# 3b. Plan and submit the tiny batch (one array task per case, one CPU each).
if [ -n "$PRESET" ]; then base="\"preset\": \"$PRESET\""; else base="\"base_case\": \"$BASE_CASE\""; fi
cat > "$WORK/sweep.json" <<SWEEP
{"name": "slurm-demo", $base, "phi_clay_deg": $PHI_CLAY,
 "clay_thickness_m": [], "slurm": {"time": "01:00:00", "cpus_per_task": 1}}
SWEEP
"$SMEAR" calibrate plan "$WORK/sweep.json" --out "$WORK/batch" >&2
n_cases=$(grep -c '"id"' "$WORK/batch/manifest.json")
t0=$(date +%s)
log "sbatch --wait $WORK/batch/submit.sbatch ($n_cases array tasks, timeout ${TIMEOUT}s)"
rc=0
timeout "$TIMEOUT" sbatch --wait "$WORK/batch/submit.sbatch" >&2 || rc=$?
t1=$(date +%s)
n_done=$(find "$WORK/batch/runs" -name result.json | wc -l)
log "array job finished (sbatch status $rc) in $((t1 - t0)) s: $n_done of $n_cases results"
for f in "$WORK"/batch/logs/slurm-*.out; do [ -f "$f" ] && { echo "--- $f"; tail -3 "$f"; } >&2; done

# 4. Fit.
"$SMEAR" calibrate fit "$WORK/batch" --out "$WORK/calibration.json" --plot "$WORK/fig4.png"
[ "$n_done" -eq "$n_cases" ] || { log "some array tasks wrote no result"; exit 1; }
log "done: $WORK/calibration.json, $WORK/fig4.png"
