# The suite's convergence-order experiment on this project's own robot:
#   dircon run experiments/lab_convergence.yaml      (results go to experiments/results/)
experiment: convergence_order
description: DIRCON vs backward Euler on the lab arm (a robot outside the suite)
seed: 3
params:
  methods: [dircon, backward_euler]
  N: [8, 16, 32]
  input_segments: 8
  error_floor_factor: 10.0    # errors below 10 x the reference's tolerance-refinement bound are not fitted
  baumgarte_rate: 10.0
  reference: {rtol: 1.0e-12, check_rtol: 1.0e-13, stop_at_outputs: false}
  solver: {tol: 1.0e-10, constr_viol_tol: 1.0e-10, max_iter: 300, max_cpu_time: 60.0, accept_acceptable: true}
  systems:
    - {robot: acrobot, contacts: [], horizon: 1.0, input_amplitude: 0.2, velocity_scale: 1.0}
tiers:
  quick: {N: [8, 16]}
  full: {}
