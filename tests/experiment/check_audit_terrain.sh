#!/usr/bin/env bash
# `dircon audit` without --config audits a stored plan on the plan's own
# terrain, not flat ground: the stored climb (its file predates the stored
# terrain key) on the step its provenance's config names. On flat ground the
# climb's feet on top of the step would not be checked against the step solid.
# usage: check_audit_terrain.sh <dircon> <source dir>
set -uo pipefail
dircon=$1 src=$2
text=$("$dircon" audit "$src/results/planar_climb/dircon.best.trajectory.json" 2>&1)
status=$?
if [ "$status" -gt 1 ]; then echo "FAIL: dircon audit exited $status"; echo "$text"; exit 1; fi
line=$(grep -m1 "^dircon audit " <<<"$text")
if ! grep -q "terrain step (x >= " <<<"$line"; then
  echo "FAIL: the climb was not audited on its step: $line"; exit 1
fi
if ! grep -q "provenance" <<<"$line"; then echo "FAIL: the terrain's source is not named: $line"; exit 1; fi
echo "ok: $line"
