# Convergence order of the transcriptions against a SUNDIALS IDA reference
# (paper §III-A, Theorem 1, eq. 10). Forward prediction: x0 on the manifold
# and the input signal are fixed; each transcription solves for the rest.
#   dircon run experiments/convergence_order.yaml --tier quick
experiment: convergence_order
description: DIRCON vs naive Hermite-Simpson, backward Euler and Baumgarte HS, error vs h
seed: 1
params:
  methods: [dircon, naive_hs, backward_euler, baumgarte_hs]
  N: [8, 16, 32, 64, 128, 256]
  input_segments: 8          # the input is a first-order hold on 8 segments, shared by every N
  error_floor_factor: 10.0    # errors below 10 x the reference's tolerance-refinement bound are not fitted
  baumgarte_rate: 10.0
  reference: {rtol: 1.0e-12, check_rtol: 1.0e-13, stop_at_outputs: false}
  # Forward prediction is a feasibility problem: Ipopt's "acceptable" level is
  # taken when the constraints hold to constr_viol_tol (status kept in the CSV).
  solver: {tol: 1.0e-10, constr_viol_tol: 1.0e-10, max_iter: 300, max_cpu_time: 300.0, accept_acceptable: true}
  systems:
    - {robot: pendulum_maximal, contacts: [], horizon: 1.0, input_amplitude: 0.0, velocity_scale: 1.0}
    - {robot: four_bar, contacts: [], horizon: 1.0, input_amplitude: 0.1, velocity_scale: 0.5}
    - name: planar_biped_double_support
      robot: planar_biped
      contacts: [left_toe, left_heel, right_toe, right_heel]
      horizon: 0.1             # free fall of the passive-ankle chain; longer reaches a straight-knee singularity
      input_amplitude: 5.0
      velocity_scale: 0.1
    - {robot: acrobot, contacts: [], horizon: 1.0, input_amplitude: 1.0, velocity_scale: 1.0}
tiers:
  quick:
    N: [8, 16, 32, 64]
    methods: [dircon, naive_hs, backward_euler]
    systems:
      - {robot: pendulum_maximal, contacts: [], horizon: 1.0, input_amplitude: 0.0, velocity_scale: 1.0}
      - {robot: four_bar, contacts: [], horizon: 1.0, input_amplitude: 0.1, velocity_scale: 0.5}
  full: {}
