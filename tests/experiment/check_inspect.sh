#!/usr/bin/env bash
# `dircon inspect` as a user runs it (issue 23):
#  1. on a robot of robots/ (four_bar: a loop) and on a URDF pattern with a
#     mimic joint, a visual defect and a repaired inertia: exit 0 and the
#     summary lines (DOF, coordinates with limits, bodies, mass, contacts,
#     loops, warnings);
#  2. on a missing file, a malformed URDF and a refused one: exit 1 and an
#     error naming the file.
# usage: check_inspect.sh <dircon> <source dir>
set -uo pipefail
dircon=$1 src=$2
verb=inspect
source "$(dirname "$0")/cli_checks.sh"
run 0 "$src/robots/four_bar"
expect "$text" "model: four_bar" "DOF: nq = 3, nv = 3, nu = 1" "crank revolute" "actuated u0 (20)" \
  "total mass:" "loops (1" "ground_pivot_d: point to world" "warnings (0)"
run 0 "$src/robots/box_with_leg/model.yaml"
expect "$text" "contacts (" "base: planar floating"
p=$src/tests/multibody/urdf_patterns
run 0 "$p/panda_pattern.yaml"
expect "$text" "DOF: nq = 9" "panda_finger_joint2 prismatic [0, 0.04] velocity 0.2, effort 20" \
  "mimics panda_finger_joint1 (x 1 + 0)" "mimic:panda_finger_joint2: joint coupling"
run 0 "$p/atlas_fixed_pattern.urdf"
expect "$text" "base: fixed" "warnings (1)" "link 'hokuyo_link'" "<visual>/<collision> elements are ignored"
run 0 "$p/talos_reduced_pattern.yaml"
expect "$text" "inertia_repair: balance (2 links changed)" "link 'gripper_right_inner_double_link'" "changed them by"
scratch=$(mktemp -d); trap 'rm -rf "$scratch"' EXIT
run 1 "$scratch/nothing.yaml"
expect "$text" "error: $scratch/nothing.yaml"
printf '<robot name="r"><link name="a"' >"$scratch/broken.urdf"
run 1 "$scratch/broken.urdf"
expect "$text" "error: $scratch/broken.urdf" "URDF could not be parsed"
run 1 "$p/anymal_pattern.yaml"
expect "$text" "anymal_pattern.urdf" "link 'base' <inertial>" "triangle inequality"
run 2
[ $fail = 0 ] && echo "inspect: all checks passed"
exit $fail
