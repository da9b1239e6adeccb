# Paper §III-C, §IV-A, Fig. 5: the planar walk in closed loop through its
# impacts. The stored one-step plan (periodic under the model's mirror map)
# is run for four steps, mirrored step to step, in the simulator (src/sim)
# from the plan's start state, under the QP controller of eq. (24) on the
# plan's hybrid TVLQR (the paper's planar weights), and, as the ablation the
# paper argues for, under the plain TVLQR law u0 - K x~ saturated at the
# torque limits and open loop. A better plan drops in through `plan`.
#   dircon run experiments/planar_biped_track.yaml --tier quick --out /tmp/res
#   python3 paper_figures/plot_tracking.py /tmp/res/planar_biped_track/executed.csv /tmp/fig5.png
experiment: tracking
description: planar biped walk, four mirrored steps in closed loop (QP, TVLQR, open loop) through impacts
seed: 1
params:
  robot: planar_biped
  plan: ../results/planar_biped_walk/dircon.best.trajectory.json
  forward_coordinate: base_x
  steps: 4
  controllers: [qp, tvlqr, open_loop]
  control_rate: 1000.0
  lqr: {position_weight: 100.0, velocity_weight: 1.0, input_weight: 0.01}   # paper §IV-A
  friction: 1.0                      # the QP's mu: the plan's (experiments/planar_biped_walk.yaml)
  # The simulated ground: mu 1.5, not the plan's 1.0. The stored plan holds
  # the stance heel's force on its friction cone's edge in double support,
  # and at mu = 1 the simulated heel starts to slip at t = 19 ms and chatters
  # (slip start / stop at one time). rtol 1e-8 (the simulator's default is
  # 1e-10); max_steps is the CPU budget of a run: beyond it the run ends as a
  # reported integrator failure (kTooMuchWork), never a result.
  # src/experiment/README.md, "tracking", has what ends the runs today.
  simulator: {friction: 1.5, rtol: 1.0e-8, max_steps: 300000}
  track_foothold_offset: true        # a foot that lands off its spot is not an error (src/control/README.md)
  tracked_coordinates: [base_pitch, back, left_hip, left_knee, left_ankle, right_hip, right_knee, right_ankle]
  impact_window: 0.05
  periodicity_tolerance: 1.0e-6
  fall: {pelvis_body: pelvis, min_pelvis_height: 0.6, max_torso_angle: 0.8, foot_bodies: [left_foot, right_foot]}
tiers:
  # The quick tier: one step, QP and open loop, a budget of 10000 IDA steps
  # (the walk's closed loop spends it in the first double support: README).
  quick:
    steps: 1
    controllers: [qp, open_loop]
    simulator: {max_steps: 10000}
  full: {}
