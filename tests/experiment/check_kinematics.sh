#!/usr/bin/env bash
# `dircon kinematics` as a user (or paper_figures/) runs it (issue 22), with
# no Python involved (python_plot_trajectory checks the figures):
#  1. on the stored box landing plan (it stores no terrain): exit 0, a JSON
#     file of format dircon_plan_kinematics with the plan's robot, the
#     fallback terrain named, and as many samples per mode as asked;
#  2. bad input: --samples outside [2, 2000], no --out (exit 2, the usage
#     naming the option); a missing trajectory file, another experiment's
#     config, /dev/full as --out (exit 1, an error naming it); nothing
#     half-written left behind.
# usage: check_kinematics.sh <dircon> <source dir>
set -uo pipefail
dircon=$1 src=$2
plan=$src/results/convergence_order/box_landing.dircon.N8.trajectory.json
scratch=$(mktemp -d); trap 'rm -rf "$scratch"' EXIT
verb=kinematics
source "$(dirname "$0")/cli_checks.sh"
run 0 "$plan" --out "$scratch/k.json" --samples 4
expect "$text" "samples of 2 mode(s)" "terrain flat" "stores no terrain"
doc=$(cat "$scratch/k.json" 2>/dev/null)
expect "$doc" '"format":"dircon_plan_kinematics"' '"name":"box_with_leg"' '"kind":"flat"' '"contact_force_W"' \
  '"source":"flat ground at z = 0, where convergence_order plans land'
# 4 per mode (2 inside it, at 1/3 and 2/3) merged with the 17 state breakpoints (knots and collocation points) of each of the 2 modes.
n=$(grep -o '"mode":\[[0-9,]*\]' "$scratch/k.json" | tr -cd ',' | wc -c)
if [ "$((n + 1))" != 38 ]; then echo "FAIL: $((n + 1)) samples, expected 2 x 19 = 38"; fail=1; fi
run 2 "$plan" --out "$scratch/x.json" --samples 1
expect "$text" "--samples: expected an integer in [2, 2000], got '1'"
run 2 "$plan" --out "$scratch/x.json" --samples 2001
expect "$text" "--samples"
run 2 "$plan"
expect "$text" "missing required option --out" "usage: dircon kinematics"
run 1 "$scratch/absent.trajectory.json" --out "$scratch/x.json"
expect "$text" "error: $scratch/absent.trajectory.json"
run 1 "$plan" --out "$scratch/x.json" --config "$src/experiments/convergence_order.yaml"
expect "$text" "convergence_order.yaml: experiment: 'convergence_order' is not trajectory_optimization"
run 1 "$plan" --out /dev/full
expect "$text" "/dev/full"
if ls -A "$scratch" | grep -qv '^k.json$'; then echo "FAIL: left behind: $(ls -A "$scratch")"; fail=1; fi
[ $fail = 0 ] && echo "kinematics: all checks passed"
exit $fail
