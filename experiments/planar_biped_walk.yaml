# Paper §IV-A: limit-cycle walking of the underactuated planar biped
# (passive ankles 10 N m/rad, 2 N m s/rad: robots/planar_biped/model.yaml).
# One step: double support (both feet flat, left ahead) -> left single
# support (the right foot swings, released without impulse) -> double support
# (the right foot strikes flat: impact, eqs. 15-16), periodic with the model's
# mirror map, so that the right foot ahead at the end is the left foot ahead
# at the start of the next step. This file is the problem's one definition:
# the tests and benchmarks load it (experiment::loadTrajectoryProblem). Its
# mesh, 31 single-support knots (not 11) and double-support steps of at most
# 0.04 s (not 0.1 s), is what the between-knots manifold check needs
# (results/README.md, "Planar walking": 2 of 10 seeds pass with 11 knots, 10 of 10 here).
#   dircon run experiments/planar_biped_walk.yaml --tier quick --out /tmp/res
experiment: trajectory_optimization
description: planar biped periodic walking step, minimum effort, DIRCON vs backward Euler from seeded guesses
seed: 1
params:
  robot: planar_biped
  terrain: {kind: flat}
  methods: [dircon, backward_euler]
  modes:
    # h >= 0.02 s per double-support step: each double-support phase lasts at
    # least 2 x 0.02 = 0.04 s (the optimum ends there: effort prefers short
    # double support); without a lower bound it collapses to an instant.
    # h <= 0.04 s: seeds whose double-support h ran to 0.1 s used a large
    # velocity correction gamma (12-22) there and left the manifold between
    # knots by 2-12 mm (rejected; open-loop replay of that segment off by 10).
    - name: double
      contacts: [left_toe, left_heel, right_toe, right_heel]
      knots: 3
      h: 0.03
      h_bounds: [0.02, 0.04]
      friction: {all: {mu: 1.0, model: polyhedron}}   # in the plane the 2-facet polyhedron is the exact cone (and linear)
    # 31 knots (h ~ 0.02 s): with 11 (h ~ 0.065 s) most seeds put a torque
    # and acceleration spike (|u_1 - u_0| ~ 100 N m, |a_1 - a_0| ~ 800
    # rad/s^2) into the first swing segment, which Hermite-Simpson resolves
    # poorly (single support has real eigenvalues near +-40 /s: h mu ~ 2.6);
    # the stance foot is 1 mm off its manifold at that segment's collocation
    # point and the IDA replay of that one segment is off by 6 (README,
    # "Planar walking"). Measured: 11 knots 2/10 seeds pass the check, 21
    # knots 4/10, 31 knots 4/10; with the h <= 0.04 s above, 21 knots 7/10
    # and 31 knots 10/10.
    - name: left_stance
      contacts: [left_toe, left_heel]
      knots: 31
      h: 0.05
      h_bounds: [0.02, 0.15]
      friction: {all: {mu: 1.0, model: polyhedron}}
      clearance: {right_toe: 0.03, right_heel: 0.03}   # swing foot 3 cm above the ground at mid-swing
    - name: double_again
      contacts: [left_toe, left_heel, right_toe, right_heel]
      knots: 3
      h: 0.03
      h_bounds: [0.02, 0.04]
      friction: {all: {mu: 1.0, model: polyhedron}}
  limits: {joints: true, torques: true}
  costs:
    effort: {weight: 1.0}        # h Σ uᵀu (Simpson), the paper's objective
    acceleration: 1.0e-4         # the paper's smoothing term 1e-4 Σ ‖f̄(x_k, u_k, λ_k)‖²
  forward_coordinate: base_x
  periodic: {mirror: model, forward_coordinates: [base_x]}
  # Without a speed bound minimum effort has no minimiser (the robot stands
  # or falls with zero torque; README, "Why the planar biped step did not
  # converge", item 1). The paper gives no speed; 0.3 m/s is a slow walk
  # (measured optimum: a 0.19-0.23 m step in 0.64-0.76 s), slow enough for the
  # swing mesh to keep the stance foot on its manifold between knots. The
  # bound is active at the optimum (effort grows with speed).
  min_average_speed: 0.3
  initial_guess: {input_amplitude: 1.0}   # §V: home pose at every knot, white-noise inputs N(0, 1 N m)
  seeds: 10
  # tol 1e-6: L-BFGS's dual infeasibility levels off at 1e-7..1e-6 on costs of
  # 1e2..1e3; bound_relax_factor 0: the double-support h ends at h_min, and
  # Ipopt's 1e-8 relaxation of that bound became a 3e-5..2e-4 defect violation
  # once projected back (results/README.md, "Why the planar biped step did not converge").
  solver: {tol: 1.0e-6, constr_viol_tol: 1.0e-8, max_iter: 3000, max_cpu_time: 120.0, bound_relax_factor: 0.0}
  success_violation: 1.0e-6
  open_loop: {rtol: 1.0e-10}
tiers:
  # max_cpu_time in the quick tier: a safety net only, far above any solve (CTest's TIMEOUT
  # comes first); max_iter decides the outcome, so it does not depend on the machine's load.
  # max_iter 1000 in the quick tier: DIRCON's two seeds solve in 389 and 409
  # iterations; backward Euler's fail either way (with 3000: seed 0 Solved at
  # 1699 but off the manifold between knots, seed 1 max_iterations at 3000,
  # 66 s CPU of the tier's 78), so the cap halves the CI time and changes no
  # baseline number. The full tier keeps 3000.
  quick:
    seeds: 2
    solver: {max_iter: 1000, max_cpu_time: 3600.0}
  full: {workers: 1}   # one solve at a time on the shared 2-core machine (metrics do not depend on it)
  # Cost of transport against speed (issue 18; experiment/speed_sweep.h):
  # the same step solved at each speed bound, 3 seeds each, DIRCON only.
  #   dircon run experiments/planar_biped_walk.yaml --tier speed_sweep --out /tmp/res
  speed_sweep: {speed_sweep: [0.2, 0.4, 0.6, 0.8, 1.0, 1.2], seeds: 3, methods: [dircon], workers: 1}
