# Paper §IV-B, Fig. 6: the planar climber climbs a 0.3 m step with its hand
# and feet through five contact modes, from standing at rest before the step
# to standing statically stable on its top, in under 3 s. The contact
# sequence (the paper does not list it; README, "The planar climb"):
#   stand        both feet flat on the ground (static start)
#   reach        + the hand on the step top (impact of the hand)
#   swing_left   hand + right foot; the left foot swings up (lift-off, no impulse)
#   swing_right  hand + left foot flat on the top (impact); the right foot
#                lifts off at the same instant and swings up
#   stand_top    both feet flat on the top (impact of the right foot, the hand
#                releases), ending statically stable: v = 0 and vdot = 0
# The one definition of the climb: test_dircon_planar_climb loads this file
# (tests/transcription/paper_problems.h, experiment::loadTrajectoryProblem).
# Its parameters were measured with the test builder it replaced
# (tests/transcription/planar_climb.h and the climb_explore driver, removed
# after cd2bf49; README, "The planar climb").
#   dircon run experiments/planar_climb.yaml --tier quick --out /tmp/res
experiment: trajectory_optimization
description: planar climber climbs a 0.3 m step with hand and feet in five contact modes (paper Sec. IV-B, Fig. 6)
seed: 1
params:
  robot: planar_climber
  # The riser at x = 0.35 m; the toes start 8 cm before it (stand's nominal pose).
  terrain: {kind: step, step_x: 0.35, step_height: 0.3}
  methods: [dircon]
  # Nominal poses (each mode's constant state seed, paper §V; the touchdowns
  # touch their surface there, which the transcription requires) are
  # solved by poseWithContactsAt (Gauss-Newton on the contact points; the
  # removed planar_climb.h, at cd2bf49) and checked by test_dircon_planar_climb: the
  # home pose before the step; bent forward with the hand 0.25 m beyond the
  # riser on the top; the left heel 0.10 m beyond the riser on the top; the
  # home pose on the top. Every mode: free h in [0.02, 0.3] s (the optimum
  # chooses 0.02 s in stand and reach, where nothing moves much, and
  # 0.2-0.3 s in the swings); 2-facet friction = the exact planar cone, mu 1.
  # K = 6 per mode: measured (seeds 1-3) K = 6 Solved and passes
  # the manifold check from every seed; at K = 8 two of three seeds fail the
  # between-knots check (the stance foot 1.4 mm into the ground in the last
  # segment of swing_left, before the left foot's impact) and at K = 10 the
  # check fails or restoration fails: the optimum sharpens its motion at the
  # mode boundaries as h shrinks, so a finer mesh does not lower that error.
  modes:
    - name: stand
      contacts: [left_toe, left_heel, right_toe, right_heel]
      knots: 6
      h: 0.1
      h_bounds: [0.02, 0.3]
      q_nominal: {base_x: 0.13288506889706214}
      friction: {all: {mu: 1.0, model: polyhedron}}
    - name: reach
      contacts: [left_toe, left_heel, right_toe, right_heel, hand]
      knots: 6
      h: 0.1
      h_bounds: [0.02, 0.3]
      q_nominal: {base_x: 0.38851989906637008, base_z: 0.89232285803498501, base_pitch: 0.8413921403793122,
                  left_hip: -0.81939687564429764, left_knee: 0.51870826254996649, left_ankle: -0.54070352728498106,
                  right_hip: -0.81939687564429686, right_knee: 0.51870826254996527, right_ankle: -0.54070352728498061,
                  shoulder: -0.44041062761552502, elbow: -0.23449844221480151}
      friction: {all: {mu: 1.0, model: polyhedron}}
    - name: swing_left
      contacts: [right_toe, right_heel, hand]
      knots: 6
      h: 0.1
      h_bounds: [0.02, 0.3]
      q_nominal: {base_x: 0.38851989906637008, base_z: 0.89232285803498501, base_pitch: 0.8413921403793122,
                  left_hip: -0.81939687564429764, left_knee: 0.51870826254996649, left_ankle: -0.54070352728498106,
                  right_hip: -0.81939687564429686, right_knee: 0.51870826254996527, right_ankle: -0.54070352728498061,
                  shoulder: -0.44041062761552502, elbow: -0.23449844221480151}
      friction: {all: {mu: 1.0, model: polyhedron}}
      # The swing foot 5 cm above the terrain under it at mid-swing. Inactive at
      # the optimum (measured 2026-12-22, quick tier, either start: the same plan
      # without it, the swing toe peaking at 1.06 m): not what lifts the foot.
      clearance: {left_toe: 0.05, left_heel: 0.05}
    - name: swing_right
      contacts: [left_toe, left_heel, hand]
      knots: 6
      h: 0.1
      h_bounds: [0.02, 0.3]
      q_nominal: {base_x: 0.41900367057657567, base_z: 0.88525315302434104, base_pitch: 0.83851365847567194,
                  left_hip: -2.3365220590226579, left_knee: 2.0889793541814119, left_ankle: -0.59097095363442609,
                  right_hip: -0.7409366951605183, right_knee: 0.45069818869402423, right_ankle: -0.54827515200917787,
                  shoulder: -0.43868919379314386, elbow: -0.17389477117880178}
      friction: {all: {mu: 1.0, model: polyhedron}}
      clearance: {right_toe: 0.05, right_heel: 0.05}
    - name: stand_top
      contacts: [left_toe, left_heel, right_toe, right_heel]
      knots: 6
      h: 0.1
      h_bounds: [0.02, 0.3]
      q_nominal: {base_x: 0.5732850688970621, base_z: 1.2154106200870167}
      friction: {all: {mu: 1.0, model: polyhedron}}
  limits: {joints: true, torques: true}   # the model's joints are continuous; torque limits bind (elbow)
  # Measured (knees, arm, both dropped in turn): without these
  # bounds seeds reach max_iter 3000 (the knees straighten, the leg Jacobian
  # turns singular and gamma grows; the elbow bends backwards): the knees stay
  # bent, the arm within one turn, the elbow one way.
  # The hips within [-2.6, 0.8] rad (flexion up to 150 deg): without it the
  # optimum swings the left leg up over the head (hip -3.5 rad; the model's
  # joints are continuous).
  coordinate_bounds: {left_knee: [0.2, 2.6], right_knee: [0.2, 2.6], shoulder: [-3.14, 3.14], elbow: [-2.6, 0.0],
                      left_hip: [-2.6, 0.8], right_hip: [-2.6, 0.8]}
  costs:
    effort: {weight: 1.0e-3}     # w ∫ uᵀu dt, scaled so that the cost is O(100)
    # The smoothing term at 30x the effort weight, not the paper's 1e-4 x:
    # measured at K = 6: 1e-4 Solved in
    # 2073 iterations but the hand left the step top by 1.4 mm between the
    # last knots of swing_right (arm and leg thrown at 8-17 rad/s into the
    # impact; manifold check failed); 1e-3 still off (2.7 mm); 1e-2 Solved
    # from every seed but 4 of this file's 10 seeds reached a second optimum
    # whose stance foot leaves the ground by 2.08 mm between the last knots
    # of swing_left (bound 1.99 mm); 3e-2: 10 of 10 pass (the 3 s duration
    # bound is then active: smoother means slower).
    acceleration: 3.0e-2
    force_regularization: 1.0e-5 # least-norm forces of the flat feet (their x rows coincide)
  forward_coordinate: base_x
  total_duration_bounds: [0.0, 3.0]   # paper: "less than 3 seconds"
  # Static start standing upright, feet flat: x_0 = (stand's nominal pose, 0),
  # the home pose with the toes 8 cm before the riser (issue 18, "the climb as
  # in Fig. 6"; until 2026-12-22 only base_x was fixed and the optimum started
  # from a crouch). Measured (quick tier, 2026-12-22): see results/README.md,
  # "The planar climb", 2026-12-22.
  initial_state: {static: true, pose: nominal}
  # Statically stable on the top, upright: pelvis at least 0.8 m above the
  # top (home pose 0.915 m), torso pitch within 0.2 rad.
  final_state: {static: true, q_bounds: {base_z: [1.1, 1.6], base_pitch: [-0.2, 0.2]}}
  initial_guess: {input_amplitude: 1.0}   # §V: nominal poses, white-noise inputs N(0, 1 N m)
  # (states: keyframes, each mode from its nominal pose to the next's, measured
  # 2026-12-22: 0 of 2 quick seeds with or without the guards, where this
  # constant guess solves 2 of 2 without them; results/README.md, "The planar climb")
  seeds: 10
  # tol 1e-6 and bound_relax_factor 0 as for the walks (v = 0 exact at the
  # static knots); forces x1e-3 and torques x1e-2 in Ipopt's iterates
  # (Transcription::variableScaling): the robot weighs ~1.5 kN, torques reach
  # 100-200 N m.
  solver: {tol: 1.0e-6, constr_viol_tol: 1.0e-8, max_iter: 3000, max_cpu_time: 170.0,
           bound_relax_factor: 0.0, variable_scaling: {forces: 1.0e-3, inputs: 1.0e-2}}
  success_violation: 1.0e-6
  open_loop: {rtol: 1.0e-8}
  workers: 1
  # guards (default on: terrain gap of the swing soles, joint and speed limits at
  # the collocation points): measured 2026-12-22 from the standing start, quick
  # tier: without them 2 of 2 Solved (cost 194.5, 205.1) but the swing toe passes
  # 150 mm through the step between knots (audit_failed:penetration); with them
  # 0 of 2 (cost 838, off the manifold between knots by 20.7 mm; max_iter).
tiers:
  # The full tier's mesh with its first 2 seeds (the same sub-run seeds):
  # measured, K = 5 at acceleration 3e-2 reached max_iter from one of them.
  # max_cpu_time in the quick tier: a safety net only, far above any solve (CTest's TIMEOUT
  # comes first); max_iter decides the outcome, so it does not depend on the machine's load.
  # max_iter 1000 in the quick tier: from the standing start seed 1 runs to the
  # full tier's 3000 with the guards (67 s CPU, 2026-12-22); its verdict is the
  # same at 1000 (neither seed passes), at a third of the CI time.
  quick:
    seeds: 2
    solver: {max_cpu_time: 3600.0, max_iter: 1000}
  full: {}
