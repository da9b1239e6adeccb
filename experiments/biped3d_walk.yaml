# Paper §IV-C: periodic 3D walking of the Atlas-like biped3d (18 DOF, 8 sole
# corners) at >= 1 m/s with single and double support and ankle push-off.
# Half a cycle, closed by the model file's mirror map (x_0 = M x_end up to
# the forward translation):
#   left_stance  left foot flat (4 corners), right foot swings, >= 5 cm
#                clearance of its corners at the middle knot
#   strike       right heel corners strike (impact), the left heel lifts: the
#                rear (left) toe corners push off in double support
#   right_flat   right toe corners strike (impact), the left toe lifts; a short
#                piece of right single support whose end mirrors the start of
#                left_stance (the cycle boundary then lies in single support,
#                where x is continuous)
# Seeded as §V: every knot at the home pose, white-noise inputs. Costs as in
# the paper: effort plus 1e-4 of the squared accelerations; a 1e-6 force
# regularisation picks the least-norm corner forces (a flat foot's 12 corner
# rows have rank 6). Ipopt iterates on forces scaled by 1e-3 (~1/(M g)) and
# torques by 1e-2 (solver.variable_scaling): without it L-BFGS needs > 3000
# iterations on single support alone (README, "biped3d walking"); the bounds
# are kept exact (bound_relax_factor 0): the hip-yaw limits are active and
# Ipopt's relaxation of them leaves 3e-6 on the dynamics.
#   dircon run experiments/biped3d_walk.yaml --tier quick --out /tmp/res
experiment: trajectory_optimization
description: biped3d periodic walking at >= 1 m/s with heel strike and toe push-off (paper Sec. IV-C)
seed: 1
params:
  robot: biped3d
  terrain: {kind: flat}
  methods: [dircon]
  modes:
    - name: left_stance
      contacts: [left_toe_left, left_toe_right, left_heel_left, left_heel_right]
      knots: 5
      h: 0.04
      h_bounds: [0.01, 0.1]
      friction: {all: {mu: 1.0, model: polyhedron, facets: 4}}
      clearance: {right_toe_left: 0.05, right_toe_right: 0.05, right_heel_left: 0.05, right_heel_right: 0.05}
    - name: strike
      contacts: [right_heel_left, right_heel_right, left_toe_left, left_toe_right]
      knots: 5
      h: 0.04
      h_bounds: [0.01, 0.1]
      friction: {all: {mu: 1.0, model: polyhedron, facets: 4}}
    - name: right_flat
      contacts: [right_toe_left, right_toe_right, right_heel_left, right_heel_right]
      knots: 2
      h: 0.04
      h_bounds: [0.01, 0.1]
      friction: {all: {mu: 1.0, model: polyhedron, facets: 4}}
  costs:
    effort: {weight: 1.0e-3}
    acceleration: 1.0e-4
    force_regularization: 1.0e-6
  forward_coordinate: base_x
  periodic: {mirror: model, forward_coordinates: [base_x]}
  min_average_speed: 1.0
  initial_guess: {input_amplitude: 10.0}
  seeds: 10
  # max_iter 12000: with 4000, seeds 3 and 4 stopped at the limit (93 and
  # 105 s CPU); with 12000 seed 3 solves in 5482 iterations (126 s) and seed 4
  # ends in Restoration_Failed after 6987 (173 s): 8 of 10 instead of 7. The
  # CPU cap stays at the issue's 10-minute target per solve.
  solver: {tol: 1.0e-6, constr_viol_tol: 1.0e-8, max_iter: 12000, max_cpu_time: 600.0,
           bound_relax_factor: 0.0, variable_scaling: {forces: 1.0e-3, inputs: 1.0e-2}}
  open_loop: {rtol: 1.0e-8}
tiers:
  # Quick tier (CI): seeds 0 and 1, which solve in 1555 and 3053 iterations;
  # max_iter 6000 (not a CPU limit) bounds a seed that would not converge.
  # max_cpu_time in the quick tier: a safety net only, far above any solve (CTest's TIMEOUT
  # comes first); max_iter decides the outcome, so it does not depend on the machine's load.
  quick: {seeds: 2, solver: {max_iter: 6000, max_cpu_time: 3600.0}}
  full: {}
