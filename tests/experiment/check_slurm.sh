#!/usr/bin/env bash
# The experiment matrix on Slurm (issue 20), for real: a single-node cluster
# (munged, slurmctld, slurmd; every file, socket and port of its own under a
# temporary directory, nothing in /etc touched) runs a small campaign as array
# jobs, and the results must equal a local run's.
#   1. a bad --partition is refused by name before anything runs;
#   2. local run vs `dircon run --slurm --chunk-size 2`: identical metrics
#      (timing metrics aside) and provenance campaign.mode == slurm;
#   3. one array task killed (SIGKILL, DIRCON_FAULT_SUBRUN): the run refuses to
#      write results and names the missing sub-run; `dircon merge` refuses too,
#      `dircon merge --allow-missing` writes them with the sub-run marked
#      failed (failures.json, provenance campaign.missing);
#   4. a submission that fails (sbatch refuses the job): every sub-run reported
#      missing, no results;
#   5. `--slurm --resume` resubmits only the missing sub-runs: identical metrics.
# Exit 77 (CTest SKIP_RETURN_CODE) with the reason where Slurm cannot start:
# not installed (scripts/install_deps.sh installs slurm-wlm and munge), not
# root, or the daemons do not come up.
# Usage: check_slurm.sh <dircon> <source dir> <scratch dir> [experiment] [tier]
set -uo pipefail
dircon="$1"; src="$2"; scratch="$3"; example="${4:-convergence_order}"; tier="${5:-quick}"
config="$src/experiments/$example.yaml"

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
for p in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] ||
    skip "'$p' is not installed (Debian slurm-wlm and munge; scripts/install_deps.sh installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "a single-node Slurm needs root here (slurmd runs the jobs as their user)"
export PATH="$PATH:/usr/sbin"

rm -rf "$scratch"; mkdir -p "$scratch"
T="$(mktemp -d /tmp/dircon-slurm-XXXXXX)"
chmod 755 "$T"
stop_daemons() {
  for f in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  for f in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munged.pid"; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  rm -rf "$T"
}
trap stop_daemons EXIT

# ---- the cluster (recipe: shared/reference/dependency_notes.md) ----
host="$(hostname -s)"
base=$(( 20000 + ($$ % 4000) * 2 ))
mkdir -p "$T/munge" "$T/state" "$T/spool"
chmod 700 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" >/dev/null 2>&1 ||
  { dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 2>/dev/null; chmod 600 "$T/munge/munge.key"; }
munged --force --socket="$T/munge/munge.socket" --key-file="$T/munge/munge.key" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munge/munge.seed" >/dev/null 2>&1 ||
  skip "munged does not start: $(tail -3 "$T/munged.log" 2>/dev/null)"
cat > "$T/slurm.conf" <<EOF
ClusterName=dircontest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$(( base + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=4
# MinJobAge 4 s: sbatch --wait then polls every 2 s (it lengthens its poll while
# the poll is below MinJobAge / 2), and a finished job stays known longer than one poll
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$T/slurm.conf" >/dev/null 2>&1 || skip "slurmctld does not start: $(tail -3 "$T/slurmctld.log" 2>/dev/null)"
slurmd -f "$T/slurm.conf" -N "$host" >/dev/null 2>&1 || skip "slurmd does not start: $(tail -3 "$T/slurmd.log" 2>/dev/null)"
for i in $(seq 1 60); do
  state="$(sinfo --noheader --Node --format=%t 2>/dev/null | head -1)"
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "$state" = "idle" ] || skip "the Slurm node did not become idle in 60 s (state '$state'): $(tail -3 "$T/slurmctld.log" 2>/dev/null)"
echo "single-node Slurm up on $host (ports $base, $(( base + 1 ))), partition debug"

source "$(dirname "$0")/campaign_checks.sh"  # same_metrics, json_field
run() { "$dircon" run "$config" --tier "$tier" "$@"; }

# 1. A partition that does not exist: refused by name, nothing made.
out="$(run --out "$scratch/badpart" --slurm --partition nosuch 2>&1)"; rc=$?
[ $rc -eq 1 ] || fail "--partition nosuch: exit $rc, expected 1: $out"
echo "$out" | grep -q -- "--partition nosuch: no such Slurm partition (partitions: debug)" || fail "bad partition message: $out"
[ -z "$(ls -A "$scratch/badpart" 2>/dev/null)" ] || fail "--partition nosuch left files: $(ls -A "$scratch/badpart")"
echo "ok: a partition that does not exist is refused by name"

# 2. Local and Slurm: the same metrics.
start=$(date +%s)
run --out "$scratch/local" --workers 2 > "$scratch/local.log" 2>&1 || { tail -20 "$scratch/local.log"; fail "local run"; }
echo "local run: $(( $(date +%s) - start )) s"
start=$(date +%s)
run --out "$scratch/slurm" --slurm --partition debug --chunk-size 4 > "$scratch/slurm.log" 2>&1 ||
  { tail -20 "$scratch/slurm.log"; cat "$scratch"/slurm/.*.campaign/slurm-*.out 2>/dev/null | tail -20; fail "slurm run"; }
echo "slurm run: $(( $(date +%s) - start )) s"
same_metrics "$scratch/local/$example" "$scratch/slurm/$example" || fail "local and Slurm metrics differ"
[ "$(json_field "$scratch/slurm/$example/provenance.json" 'd["campaign"]["mode"]')" = slurm ] || fail "provenance campaign.mode"
jobs="$(json_field "$scratch/slurm/$example/provenance.json" 'len(d["campaign"]["slurm"]["jobs"])')"
[ "$jobs" -ge 1 ] || fail "provenance lists no Slurm job"
[ -z "$(ls -A "$scratch/slurm" | grep -v "^$example\$")" ] || fail "the Slurm run left files: $(ls -A "$scratch/slurm")"
echo "ok: local and Slurm runs give identical metrics ($jobs array job(s))"

# 3. One array task killed by a signal: missing, refused; merge refuses; --allow-missing marks it.
start=$(date +%s)
out="$(DIRCON_FAULT_SUBRUN=0.1 run --out "$scratch/fault" --slurm --chunk-size 4 2>&1)"; rc=$?
[ $rc -eq 1 ] || fail "a killed task: exit $rc, expected 1: $(echo "$out" | tail -5)"
echo "$out" | grep -q "sub-run(s) missing, no results written" || fail "a killed task: no missing report: $(echo "$out" | tail -5)"
echo "$out" | grep -q "sub-run 0.1: Slurm job [0-9]* array task 0 left no result" || fail "the missing sub-run is not named: $out"
[ ! -e "$scratch/fault/$example" ] || fail "results written with a missing sub-run"
out="$("$dircon" merge "$config" --tier "$tier" --out "$scratch/fault" 2>&1)"; rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "sub-run 0.1: not in the store" || fail "merge of an incomplete campaign: exit $rc: $out"
"$dircon" merge "$config" --tier "$tier" --out "$scratch/fault" --allow-missing > "$scratch/merge.log" 2>&1 ||
  { tail -20 "$scratch/merge.log"; fail "merge --allow-missing"; }
grep -q "missing: not in the store" "$scratch/fault/$example/failures.json" || fail "failures.json does not mark the missing sub-run"
[ "$(json_field "$scratch/fault/$example/provenance.json" 'd["campaign"]["missing"][0]["subrun"]')" = 0.1 ] ||
  fail "provenance campaign.missing does not name sub-run 0.1"
echo "ok: a killed array task: refused, merge refuses, --allow-missing marks it ($(( $(date +%s) - start )) s)"

# 4. A submission that fails (the controller refuses an unknown reservation): every sub-run missing, no results.
out="$(run --out "$scratch/nosubmit" --slurm --sbatch-option=--reservation=nosuch 2>&1)"; rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "the Slurm submission failed (sbatch exited" ||
  fail "a failed submission: exit $rc: $(echo "$out" | tail -5)"
[ ! -e "$scratch/nosubmit/$example" ] || fail "results written after a failed submission"
echo "ok: a failed submission reports its sub-runs missing"

# 5. Resume: only the missing sub-runs are submitted again; the same metrics as the local run.
rm -rf "$scratch/fault/$example"
DIRCON_FAULT_SUBRUN=0.1 run --out "$scratch/fault2" --slurm --chunk-size 4 > /dev/null 2>&1
run --out "$scratch/fault2" --slurm --chunk-size 4 --resume > "$scratch/resume.log" 2>&1 ||
  { tail -20 "$scratch/resume.log"; fail "--slurm --resume"; }
same_metrics "$scratch/local/$example" "$scratch/fault2/$example" || fail "resumed Slurm metrics differ from local"
[ "$(json_field "$scratch/fault2/$example/provenance.json" 'd["campaign"]["resumed"]')" = True ] || fail "provenance: resumed"
echo "ok: --slurm --resume completes the campaign with identical metrics"
echo "PASS"
