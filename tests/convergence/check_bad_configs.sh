#!/usr/bin/env bash
# Bad convergence-order configs: each must stop with exit 1, a message naming
# the offending key or name, and no results directory.
# usage: check_bad_configs.sh <dircon executable> <source dir> <scratch dir>
set -uo pipefail
dircon=$1 src=$2 tmp=$3
base="$src/experiments/convergence_order.yaml"
source "$(dirname "$0")/../bad_config_expect.sh"
expect unknown_key 's/^  error_floor_factor:/  error_flor_factor:/' "error_flor_factor"
expect nan_horizon '0,/horizon: 1.0/s//horizon: .nan/' "horizon"
expect unknown_robot 's/robot: pendulum_maximal/robot: pendulum_minimal/' "pendulum_minimal"
expect unknown_contact 's/contacts: \[left_toe, left_heel, right_toe, right_heel\]/contacts: [left_toe, left_hand]/' "left_hand" full
expect N_not_multiple 's/    N: \[8, 16, 32, 64\]/    N: [8, 12, 32, 64]/' "input_segments"
expect unknown_method 's/    methods: \[dircon, naive_hs, backward_euler\]/    methods: [dircon, rk4]/' "rk4"
expect unknown_hessian 's/accept_acceptable: true}/accept_acceptable: true, hessian: newton}/' "params.solver.hessian: expected one of limited_memory, exact; got 'newton'"
# Empty lists where they make no sense (issue 9): refused, not a run with no metrics.
expect empty_methods 's/    methods: \[dircon, naive_hs, backward_euler\]/    methods: []/' "tiers.quick.methods: expected a non-empty list"
expect empty_N 's/    N: \[8, 16, 32, 64\]/    N: []/' "tiers.quick.N: expected a non-empty list"
expect empty_systems '/^      - /d; s/^    systems:$/    systems: []/' "tiers.quick.systems: expected a non-empty list"
# Repeated values and names that cannot be part of a metric name, found before any work.
expect duplicate_method 's/    methods: \[dircon, naive_hs, backward_euler\]/    methods: [dircon, naive_hs, dircon]/' "tiers.quick.methods[2]: duplicate value 'dircon'"
expect duplicate_N 's/    N: \[8, 16, 32, 64\]/    N: [8, 16, 16, 64]/' "tiers.quick.N[2]: duplicate value 16"
expect duplicate_system 's/      - {robot: four_bar,/      - {robot: pendulum_maximal,/' "tiers.quick.systems[1]: duplicate entry 'pendulum_maximal'"
expect bad_metric_name 's/      - {robot: four_bar,/      - {name: "four bar", robot: four_bar,/' "'four bar' is not usable in a metric name"
# Sizes that overflow an int or exceed the memory bound (64-bit checks, before any allocation).
expect N_overflows_int 's/    N: \[8, 16, 32, 64\]/    N: [8, 536870912]/' "largest N = 536870912 is too large"
expect input_segments_near_int_max 's/^  input_segments: 8 .*/  input_segments: 2147483647/; s/    N: \[8, 16, 32, 64\]/    N: [2147483647]/' "params.input_segments: too large: input_segments + 1 must fit an int"
expect N_exceeds_memory 's/    N: \[8, 16, 32, 64\]/    N: [8, 67108864]/' "more than the bound of 4 GiB"
# The hybrid system (convergence_hybrid.h): checked before any solve.
expect unknown_landing_contact 's/landing_contact: foot/landing_contact: hand/' "landing_contact: "
expect bad_height_coordinate 's/height_coordinate: base_z /height_coordinate: base_pitch /' "does not translate contact"
# Issue 23: a quick run validates tiers.full as a full run would, the
# model-dependent checks (robots, contacts, coordinates) included.
expect full_tier_unknown_contact 's/^  full: {}$/  full: {systems: [{robot: planar_biped, contacts: [left_hand], horizon: 0.1, input_amplitude: 0.0, velocity_scale: 0.0}]}/' "tiers.full.systems[0]"
expect full_tier_unknown_landing_contact 's/^  full: {}$/  full: {hybrid_systems: [{robot: box_with_leg, landing_contact: hand, flight_time: 0.3, stance_time: 0.3, height_coordinate: base_z, input_amplitude: 0.0, velocity_scale: 0.0}]}/' "tiers.full.hybrid_systems[0].landing_contact"
expect full_tier_bad_height_coordinate 's/^  full: {}$/  full: {hybrid_systems: [{robot: box_with_leg, landing_contact: foot, flight_time: 0.3, stance_time: 0.3, height_coordinate: base_x, input_amplitude: 0.0, velocity_scale: 0.0}]}/' "does not translate contact"
expect full_tier_N_overflows_int 's/^  full: {}$/  full: {N: [8, 536870912]}/' "largest N = 536870912 is too large"
# `dircon list` refuses every config above, as `dircon run` does.
expect_listed_invalid
exit "$(bad_config_verdict)"
