#!/usr/bin/env bash
# Local sub-runs at scale (issue 20) on a real experiment: the worker count
# does not change the metrics, and a run killed midway by a real signal
# resumes from the sub-runs it stored to the same metrics.
#   1. --workers 1 and --workers 2: identical metrics.json (timing metrics aside);
#   2. SIGTERM to a running `dircon run` once it has stored some sub-runs: exit
#      143, no results and no staging directory, the campaign directory kept;
#   3. a plain rerun is refused and names --resume; --resume computes only the
#      rest: the metrics of step 1, provenance campaign.resumed, from_store > 0.
# Usage: check_campaign.sh <dircon> <source dir> <scratch dir> [experiment] [tier]
set -uo pipefail
dircon="$1"; src="$2"; scratch="$3"; example="${4:-convergence_order}"; tier="${5:-quick}"
config="$src/experiments/$example.yaml"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$scratch"; mkdir -p "$scratch"
source "$(dirname "$0")/campaign_checks.sh"  # same_metrics, json_field
run() { "$dircon" run "$config" --tier "$tier" "$@"; }

run --out "$scratch/one" --workers 1 > "$scratch/one.log" 2> "$scratch/one.err" || { tail -20 "$scratch/one.log"; fail "--workers 1"; }
run --out "$scratch/two" --workers 2 --progress > "$scratch/two.log" 2> "$scratch/two.err" ||
  { tail -20 "$scratch/two.log"; fail "--workers 2"; }
same_metrics "$scratch/one/$example" "$scratch/two/$example" || fail "1 and 2 workers give different metrics"
[ "$(json_field "$scratch/two/$example/provenance.json" 'd["campaign"]["workers"]')" = 2 ] || fail "provenance workers"
echo "ok: 1 and 2 workers give identical metrics"
# The progress line: only on a terminal (stderr here is a file) or with --progress.
progress='[0-9]+/[0-9]+ done, [0-9]+ failed, [0-9]+ resumed, [0-9.]+ s elapsed, ETA'
grep -qE "$progress" "$scratch/two.err" || fail "--progress drew no progress line: $(tail -3 "$scratch/two.err")"
grep -qE "$progress" "$scratch/one.err" && fail "a progress line into a file without --progress"
echo "ok: the progress line ($(grep -E "$progress" "$scratch/two.err" | tail -1 | sed 's/ *$//'))"

store="$scratch/killed/.$example.campaign/subruns"
"$dircon" run "$config" --tier "$tier" --out "$scratch/killed" --workers 2 > "$scratch/killed.log" 2>&1 &
pid=$!
while kill -0 $pid 2>/dev/null && [ "$(ls "$store" 2>/dev/null | grep -c '\.json$')" -lt 4 ]; do sleep 0.05; done
kill -0 $pid 2>/dev/null || fail "the run ended before it could be killed: $(tail -3 "$scratch/killed.log")"
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 143 ] || fail "killed run: exit $rc, expected 143 (SIGTERM)"
stored=$(ls "$store" | grep -c '\.json$')
[ ! -e "$scratch/killed/$example" ] || fail "a killed run wrote results"
[ -z "$(ls -A "$scratch/killed" | grep -v "^\.$example\.campaign\$")" ] || fail "a killed run left: $(ls -A "$scratch/killed")"
echo "ok: SIGTERM midway: exit 143, $stored sub-runs stored, nothing else left"

out="$(run --out "$scratch/killed" 2>&1)"; rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "holds an interrupted campaign of this experiment ($stored sub-runs stored" &&
  echo "$out" | grep -q -- "--resume" || fail "a plain rerun: exit $rc: $out"
run --out "$scratch/killed" --resume > "$scratch/resume.log" 2>&1 || { tail -20 "$scratch/resume.log"; fail "--resume"; }
same_metrics "$scratch/one/$example" "$scratch/killed/$example" || fail "resumed metrics differ"
prov="$scratch/killed/$example/provenance.json"
[ "$(json_field "$prov" 'd["campaign"]["resumed"]')" = True ] || fail "provenance: campaign.resumed"
[ "$(json_field "$prov" 'd["campaign"]["from_store"]')" = "$stored" ] || fail "provenance: campaign.from_store != $stored"
[ ! -e "$scratch/killed/.$example.campaign" ] || fail "the campaign directory outlived the results"
echo "ok: --resume took $stored sub-runs from the store and gave identical metrics"
echo PASS
