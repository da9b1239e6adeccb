#!/usr/bin/env bash
# One tier of the convergence-order experiment, as CI runs it:
#  1. run it into a scratch results dir,
#  2. compare its metrics with the stored baseline of that tier,
#  3. assert the paper's claims the issue sets: DIRCON order >= 2.8 in state
#     on every constrained system, backward Euler about 1 (0.7 .. 1.3).
# (Steps 1-2 and the claims: tests/experiment/check_experiment_tier.sh.)
# usage: check_tier.sh <dircon executable> <source dir> <scratch dir> <tier> <baseline.json> <system>...
set -euo pipefail
dircon=$1 src=$2 out=$3 tier=$4 baseline=$5
shift 5
claims=()
for system in "$@"; do
  claims+=("$system.dircon.order>=2.8" "$system.backward_euler.order>=0.7" "$system.backward_euler.order<=1.3")
done
exec bash "$src/tests/experiment/check_experiment_tier.sh" "$dircon" "$src" "$out" convergence_order "$tier" "$baseline" \
  "${claims[@]}"
