# Paper §IV-C, Fig. 7: from mid-swing of the biped3d walk
# (experiments/biped3d_walk.yaml) a complete stop within half a stride, at rest
# with the forward foot flat and the rear toe on the ground:
#   swing  the rest of the left flat-foot stance; the right foot swings forward
#   stop   the right foot lands flat (impact on its 4 corners) while the left
#          heel lifts; the robot comes to a stop in static equilibrium
#          (v = 0 and vdot = fbar = 0 at the last knot, final_state static:
#          issue 18: with v = 0 alone it ended with vdot up to 18, normal
#          forces 1546 N against a weight of 1712 N) on the right foot flat
#          and the left toe corners.
# The first state is the walk's stored best plan at its mid-swing knot (the
# middle knot of left_stance: t = 2 h of that mode; a knot, so the state lies
# on the stance manifold, which TranscriptionOptions::initial_state checks).
# After re-running the walk, set `time` to 2 h of its left_stance (its
# trajectory file's mode list) or the run refuses an off-manifold state.
# Duration bounded by 0.476 s, the half cycle of the walk's slower optimum
# (the stored best plan's half cycle is 0.283 s): a stop within half a stride. Solver settings as for the walk.
#   dircon run experiments/biped3d_halt.yaml --tier quick --out /tmp/res
experiment: trajectory_optimization
description: biped3d halt from mid-swing of the walk within half a stride (paper Sec. IV-C, Fig. 7)
seed: 1
params:
  robot: biped3d
  terrain: {kind: flat}
  methods: [dircon]
  modes:
    - name: swing
      contacts: [left_toe_left, left_toe_right, left_heel_left, left_heel_right]
      knots: 6
      h: 0.04
      h_bounds: [0.01, 0.06]
      friction: {all: {mu: 1.0, model: polyhedron, facets: 4}}
    - name: stop
      contacts: [right_toe_left, right_toe_right, right_heel_left, right_heel_right, left_toe_left, left_toe_right]
      knots: 6
      h: 0.04
      h_bounds: [0.01, 0.06]
      friction: {all: {mu: 1.0, model: polyhedron, facets: 4}}
  costs:
    effort: {weight: 1.0e-3}
    acceleration: 1.0e-4
    force_regularization: 1.0e-6
  forward_coordinate: base_x
  total_duration_bounds: [0.0, 0.476]
  initial_state:
    from_trajectory: {file: ../results/biped3d_walk/dircon.best.trajectory.json, time: 0.07128991770129021}   # 2 h of the stored plan's left_stance (results/biped3d_walk, 3c6fe27)
  final_state: {static: true}   # v = 0 and vdot = 0: stopped, not at rest for an instant (Rest::kStatic)
  initial_guess: {input_amplitude: 10.0}
  seeds: 10
  solver: {tol: 1.0e-6, constr_viol_tol: 1.0e-8, max_iter: 3000, max_cpu_time: 300.0,
           bound_relax_factor: 0.0, variable_scaling: {forces: 1.0e-3, inputs: 1.0e-2}}
  open_loop: {rtol: 1.0e-8}
tiers:
  # Quick tier (CI): seeds 0 and 1 of the full tier with at most 1000
  # iterations. With final_state at_rest seed 0 solved in 510 and seed 1
  # stopped at the limit; with static (2026-12-22) both solve (835 and 653
  # iterations, 21 + 17 s CPU, cost 55.11 against at_rest's 39.21) and both
  # fail the between-knot audit (swing toe 1.6 mm into the ground, stance
  # drift 34 mm/s): two recorded failures, as at_rest (quick baseline 0/2).
  # max_cpu_time in the quick tier: a safety net only, far above any solve (CTest's TIMEOUT
  # comes first); max_iter decides the outcome, so it does not depend on the machine's load.
  quick: {seeds: 2, solver: {max_iter: 1000, max_cpu_time: 3600.0}}
  full: {}
