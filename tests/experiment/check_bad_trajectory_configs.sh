#!/usr/bin/env bash
# Bad trajectory-optimisation configs (issue 23): each must stop with exit 1,
# a message naming the offending key, and no results directory; each is a
# quick run, so the errors in tiers.full are found by validating every tier;
# `dircon list` calls every one of them INVALID.
# usage: check_bad_trajectory_configs.sh <dircon executable> <source dir> <scratch dir>
set -uo pipefail
dircon=$1 src=$2 tmp=$3
base="$src/experiments/planar_biped_walk.yaml"
source "$(dirname "$0")/../bad_config_expect.sh"
full='s/^  full: {workers: 1}/  full: {workers: 1, FIELD}/'
in_full() { sed -e "s/FIELD/$1/" <<<"$full"; }
# Errors in tiers.full that only the model-dependent checks find.
expect full_unknown_contact "$(in_full 'mode_overrides: {double: {contacts: [left_toe, left_hand]}}')" \
  "tiers.full.mode_overrides.double.contacts[1]: robot 'planar_biped' has no contact 'left_hand'"
expect full_unknown_coordinate "$(in_full 'coordinate_bounds: {knee: [0.0, 1.0]}')" \
  "tiers.full.coordinate_bounds.knee: robot 'planar_biped' has no coordinate 'knee'"
expect full_unknown_mode_override "$(in_full 'mode_overrides: {triple: {knots: 3}}')" \
  "tiers.full.mode_overrides.triple: no mode named 'triple'"
expect full_zero_costs "$(in_full 'costs: {effort: {weight: 0.0}, acceleration: 0.0}')" "every cost weight is 0"
expect full_h_bounds_reversed "$(in_full 'mode_overrides: {double: {h_bounds: [0.04, 0.02]}}')" \
  "tiers.full.mode_overrides.double.h_bounds: min 0.040000 > max 0.020000"
# The example `dircon list` used to call valid.
expect h_bounds_reversed '0,/h_bounds: \[0.02, 0.04\]/s//h_bounds: [0.04, 0.02]/' "params.modes[0].h_bounds: min 0.040000 > max"
# Values that were accepted without a word.
expect negative_clearance 's/clearance: {right_toe: 0.03/clearance: {right_toe: -0.03/' \
  "params.modes[1].clearance.right_toe: expected a finite non-negative number"
expect total_duration_below_h_min 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  total_duration_bounds: [0.1, 0.5]/' \
  "params.total_duration_bounds: Transcription::addDurationBound: [0.100000, 0.500000] s cannot be met"
expect q_nominal_beyond_limits 's/^      knots: 31$/      knots: 31\n      q_nominal: {left_knee: 3.0}/' \
  "params.modes[1].q_nominal.left_knee: 3 is outside the joint limits [0, 2.356]"
expect initial_q_beyond_limits 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  initial_state: {q: {right_knee: -0.5}}/' \
  "params.initial_state.q.right_knee: -0.5 is outside the joint limits [0, 2.356]"
expect initial_base_x_huge 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  initial_state: {q: {base_x: 1.0e300}}/' \
  "params.initial_state.q.base_x: 1e+300 is beyond +-1e+06"
# speed_sweep (issue 18): an empty, unsorted or repeated list of speeds, a non-positive speed.
sweep() { echo "s/^  min_average_speed: 0.3\$/  min_average_speed: 0.3\n  speed_sweep: $1/"; }
expect sweep_empty "$(sweep '[]')" "params.speed_sweep: expected a non-empty list"
expect sweep_unsorted "$(sweep '[0.4, 0.2]')" "params.speed_sweep[1]: the speeds must be strictly ascending"
expect sweep_repeated "$(sweep '[0.2, 0.2]')" "params.speed_sweep[1]: the speeds must be strictly ascending"
expect sweep_negative "$(sweep '[-0.2, 0.4]')" "params.speed_sweep"
expect full_sweep_unsorted "$(in_full 'speed_sweep: [0.6, 0.4]')" "tiers.full.speed_sweep[1]: the speeds must be strictly ascending"
# Gait bounds and gait options (transcription/gait_bounds.h, experiment/gait_config.h).
expect gait_touchdown_zero 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  gait_bounds: {touchdown_normal_speed: 0.0}/' \
  "params.gait_bounds.touchdown_normal_speed: expected a finite positive number"
expect gait_step_length_reversed 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  gait_bounds: {step_length: [0.5, 0.3]}/' \
  "params.gait_bounds.step_length: min 0.500000 > max 0.300000"
expect gait_cadence_negative 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  gait_bounds: {cadence: [-10.0, 100.0]}/' \
  "params.gait_bounds.cadence[0]: expected a finite positive number"
expect gait_unknown_foot 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  gait: {feet: [left_foot, hand]}/' \
  "params.gait.feet: "
expect gait_unknown_ankle 's/^  min_average_speed: 0.3$/  min_average_speed: 0.3\n  gait: {ankle_joints: [left_ankle, ankle]}/' \
  "params.gait.ankle_joints[1]: "
expect gait_cadence_unreachable "$(in_full 'gait_bounds: {cadence: [1000.0, 2000.0]}')" \
  "tiers.full.gait_bounds: Transcription::addDurationBound"
# Mesh refinement (issue 18): tolerances, rounds and knots refused by key before any solve.
refine() { in_full "refinement: {position_tol: $1, velocity_tol: $2, max_rounds: $3, max_knots: $4}"; }
expect refinement_zero_tolerance "$(refine 0.0 0.01 3 61)" \
  "tiers.full.refinement.position_tol: expected a finite positive number"
expect refinement_nan_tolerance "$(refine 0.001 .nan 3 61)" \
  "tiers.full.refinement.velocity_tol: expected a finite positive number"
expect refinement_no_rounds "$(refine 0.001 0.01 0 61)" "tiers.full.refinement.max_rounds: expected a positive integer"
expect refinement_too_many_rounds "$(refine 0.001 0.01 11 61)" \
  "tiers.full.refinement.max_rounds: at most 10 (kMaxRefinementRounds)"
expect refinement_knots_below_the_mesh "$(refine 0.001 0.01 3 21)" \
  "tiers.full.refinement.max_knots: 21 is below the 31 knots of mode 'left_stance'"
expect refinement_knots_beyond_the_budget "$(refine 0.001 0.01 3 100000)" \
  "tiers.full.refinement.max_knots: with every mode at 100000 knots one sub-run would need about"
expect refinement_missing_key 's/^  success_violation: 1.0e-6$/  success_violation: 1.0e-6\n  refinement: {position_tol: 0.001}/' \
  "params.refinement.velocity_tol: missing required key"
expect_listed_invalid
exit "$(bad_config_verdict)"
