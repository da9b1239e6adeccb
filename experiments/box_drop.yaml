# The smallest hybrid trajectory optimisation: robots/box_with_leg released
# at rest 0.3 m above its landing pose falls (free time step), lands on its
# foot (inelastic impact, eqs. 15-16) and stands still, at minimum effort.
# Known answers: the fall takes sqrt(2 * 0.3 / g) = 0.247 s, the impulse is
# M sqrt(2 g 0.3) = 14.55 N s. The format is in experiments/README.md,
# "trajectory_optimization"; the quick tier runs in CI against
# results/baselines/box_drop.quick.json.
#   dircon run experiments/box_drop.yaml --tier quick --out /tmp/res
experiment: trajectory_optimization
description: box with a leg dropped onto its foot; DIRCON vs backward Euler from seeded guesses
seed: 1
params:
  robot: box_with_leg
  terrain: {kind: flat}
  methods: [dircon, backward_euler]
  modes:
    - name: flight
      contacts: []
      knots: 8
      h: 0.05
      h_bounds: [0.005, 0.2]
      q_nominal: {base_z: 0.5}      # the landing pose (foot on the ground), as in the home pose
    - name: stand
      contacts: [foot]
      knots: 8
      h: 0.05
      friction: {foot: {mu: 0.8, model: cone}}
  costs:
    effort: {weight: 1.0}
    force_regularization: 1.0e-6
  forward_coordinate: base_x        # distance ~ 0: no COT is reported
  initial_state:
    at_rest: true
    q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}
  final_state: {at_rest: true}
  initial_guess: {input_amplitude: 5.0}
  seeds: 10
  # bound_relax_factor 1e-8 (Ipopt's; the project default is 0, src/transcription/README.md) keeps the stored
  # baseline: with 0 DIRCON is unchanged but backward Euler's seeds land elsewhere (quick tier: median
  # cost 9.56e-4 -> 9.66e-4, best seed 0 -> 1, seed 2 infeasible -> max_iterations).
  solver: {tol: 1.0e-8, constr_viol_tol: 1.0e-9, max_iter: 500, max_cpu_time: 30.0, limited_memory_max_history: 20,
           bound_relax_factor: 1.0e-8}
  open_loop: {rtol: 1.0e-10}
tiers:
  # max_cpu_time in the quick tier: a safety net only, far above any solve (CTest's TIMEOUT
  # comes first); max_iter decides the outcome, so it does not depend on the machine's load.
  quick:
    seeds: 3
    mode_overrides: {flight: {knots: 6}, stand: {knots: 6}}
    solver: {max_cpu_time: 3600.0}
  full: {}
