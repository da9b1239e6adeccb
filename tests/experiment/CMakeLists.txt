dircon_add_test(test_experiment_framework test_config.cpp test_runner.cpp test_baseline.cpp test_workflow.cpp
                test_staging.cpp test_workers.cpp test_input_budget.cpp
                test_campaign.cpp LIBS dircon_experiment)

# The convergence figure script on a synthetic table (matplotlib is a
# declared dependency: a missing one fails this test).
add_test(NAME python_plot_convergence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence.py
          ${DIRCON_SOURCE_DIR}/paper_figures/plot_convergence.py ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_test)

# The trajectory-optimisation experiment: config errors by key, worker-count invariance.
dircon_add_test(test_trajectory_experiment test_trajectory_experiment.cpp LIBS dircon_experiment_trajopt)
dircon_add_test(test_plan_source test_plan_source.cpp LIBS dircon_experiment_trajopt)
# Mesh refinement in the sub-runs (issue 18): rounds, the stored final mesh, failed rounds, metrics.
dircon_add_test(test_trajectory_refinement test_trajectory_refinement.cpp LIBS dircon_experiment_trajopt)
# dircon_quick_tier_test(<example> <timeout s> [claims...]): the quick tier of
# experiments/<example>.yaml run into build/results-<example>-quick (dashes
# for underscores) and checked against results/baselines/<example>.quick.json
# plus the claims (check_experiment_tier.sh). The quick tiers' outcomes are
# decided by max_iter, not by CPU time (experiments/*.yaml); the TIMEOUTs
# (wall time) are hang guards only, >= 4x the wall time measured at load
# 9-14 on the shared 2-core machine (box_drop 25 s, planar_climb 63 s,
# biped3d_halt 139 s, planar_biped_walk 80 s (339 s before its quick tier
# capped max_iter at 1000), biped3d_walk 407 s).
function(dircon_quick_tier_test example timeout)
  string(REPLACE "_" "-" scratch "${example}")
  add_test(NAME ${example}_quick_tier
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_experiment_tier.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/results-${scratch}-quick ${example} quick ${example}.quick.json ${ARGN})
  set_tests_properties(${example}_quick_tier PROPERTIES TIMEOUT ${timeout})
endfunction()

# Bad trajectory-optimisation configs, each refused by key before any
# solve, errors in tiers.full by a quick run too (issue 23).
add_test(NAME trajectory_optimization_bad_configs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_trajectory_configs.sh $<TARGET_FILE:dircon>
                 ${DIRCON_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bad-trajectory-configs)
# The quick tier of experiments/box_drop.yaml against its baseline, with
# the known answers: every DIRCON seed solves and passes the between-knot
# audit, its plan replays open loop to 1e-6. (Backward Euler's plans fail
# the audit since issue 18: its stance foot moves 2.6-7.3 cm/s between the
# knots, so it has no best plan to compare with.) The flight is the exact
# parabola, so its per-segment replay and estimate are round-off (measured
# 5e-11 IDA, 1e-15 estimate) and the stance at rest as small.
dircon_quick_tier_test(box_drop 300
                       "dircon.success_rate>=1"
                       "dircon.open_loop.max_deviation<1e-6"
                       "dircon.open_loop.flight.max_segment_position<1e-8"
                       "dircon.open_loop.flight.max_segment_velocity<1e-8"
                       "dircon.error_estimate.flight.max_position<1e-10"
                       "dircon.error_estimate.stand.max_velocity<1e-10")
# The walking, climbing and halting quick tiers (paper §IV): since issue 18
# no plan passes the between-knot audit (src/trajectory/README.md,
# "Between-knot audit"; failures audit_failed:<check>), and the climb's and
# one walk seed's guarded optima fail the manifold check between knots. Their
# baselines hold these success counts (0) exactly; the claims on the best
# plans (violation, speed, duration) return when refinement makes plans pass.
dircon_quick_tier_test(planar_biped_walk 600)
dircon_quick_tier_test(biped3d_walk 1800)
dircon_quick_tier_test(planar_climb 600)
dircon_quick_tier_test(biped3d_halt 600)
# Their seconds measured on a fresh clone (CTestCostData.txt of the CI run
# at 241cfc0): without a cost file of its own (a fresh clone), ctest -j
# starts the tests in descending COST, so the longest no longer start last.
set_tests_properties(biped3d_walk_quick_tier PROPERTIES COST 63)
set_tests_properties(planar_climb_quick_tier PROPERTIES COST 47)
set_tests_properties(planar_biped_walk_quick_tier PROPERTIES COST 39)
set_tests_properties(biped3d_halt_quick_tier PROPERTIES COST 27)

# The figure across an impact (paper_figures/plot_convergence_hybrid.py) on a
# synthetic table and on the stored full tier; skipped (77) without matplotlib.
add_test(NAME python_plot_convergence_hybrid
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence_hybrid.py ${DIRCON_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_hybrid_test)
set_tests_properties(python_plot_convergence_hybrid PROPERTIES SKIP_RETURN_CODE 77)

# `dircon kinematics` on the stored box landing plan, and on bad input (issue 22).
add_test(NAME dircon_kinematics
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_kinematics.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR})
# `dircon inspect` on robots and URDF patterns, and on bad files (issue 23).
add_test(NAME dircon_inspect
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_inspect.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR})

# `dircon audit` prints the per-segment accuracy of a stored plan (issue 18).
add_test(NAME dircon_audit_accuracy
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_audit_accuracy.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR})
# `dircon audit` without --config uses the plan's own terrain (the climb's step).
add_test(NAME dircon_audit_terrain
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_audit_terrain.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR})

# The closed-loop tracking experiment (issue 19): mirrored gait, closed loop, metrics, config errors.
dircon_add_test(test_tracking_experiment test_tracking.cpp LIBS dircon_experiment_tracking)
# The tracking experiment's quick tier (issue 19): one step of the planar
# walk, QP and open loop, 10000 IDA steps each; today both runs end as
# budgeted integrator failures in the first double support
# (src/experiment/README.md, "Closed-loop tracking"). ~18 s wall at load 18.
dircon_quick_tier_test(planar_biped_track 240 "qp.control.qp_failed<=0" "qp.control.steps>=20")

# Sub-runs at scale (issue 20): 1 vs 2 workers give the same metrics, a run
# killed midway by SIGTERM resumes to the same metrics (check_campaign.sh);
# the same campaign through a single-node Slurm started by the test, a killed
# array task, a failed submission, a bad partition (check_slurm.sh; skipped,
# 77, where Slurm cannot start).
add_test(NAME campaign_workers_and_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/campaign-check)
set_tests_properties(campaign_workers_and_resume PROPERTIES TIMEOUT 600)
add_test(NAME slurm_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_slurm.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/slurm-check)
set_tests_properties(slurm_campaign PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The tracking figure (Fig. 5) script on a synthetic executed.csv (matplotlib is a declared dependency).
add_test(NAME python_plot_tracking
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_tracking.py
          ${DIRCON_SOURCE_DIR}/paper_figures/plot_tracking.py ${CMAKE_CURRENT_BINARY_DIR}/plot_tracking_test)
