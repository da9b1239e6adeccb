dircon_add_test(test_experiment_framework test_config.cpp test_runner.cpp test_baseline.cpp test_workflow.cpp
                test_staging.cpp test_workers.cpp test_input_budget.cpp LIBS dircon_experiment)

# The convergence figure script on a synthetic table (matplotlib is a
# declared dependency: a missing one fails this test).
add_test(NAME python_plot_convergence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence.py
          ${DIRCON_SOURCE_DIR}/paper_figures/plot_convergence.py ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_test)

# The trajectory-optimisation experiment: config errors by key, worker-count invariance.
if(TARGET dircon_experiment_trajectory)
  dircon_add_test(test_trajectory_experiment test_trajectory_experiment.cpp LIBS dircon_experiment_trajectory)
endif()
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

if(TARGET dircon)
  # Bad trajectory-optimisation configs, each refused by key before any
  # solve, errors in tiers.full by a quick run too (issue 23).
  add_test(NAME trajectory_optimization_bad_configs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_trajectory_configs.sh $<TARGET_FILE:dircon>
                   ${DIRCON_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bad-trajectory-configs)
  # The quick tier of experiments/box_drop.yaml against its baseline, with
  # the known answers: every DIRCON seed solves, its plan replays open loop
  # to 1e-6, backward Euler's deviates 1000x more.
  dircon_quick_tier_test(box_drop 300
                         "dircon.success_rate>=1"
                         "dircon.open_loop.max_deviation<1e-6"
                         "backward_euler.open_loop.max_deviation>1000*dircon.open_loop.max_deviation")
  # The paper's planar walking step (§IV-A), quick tier (2 seeds per method):
  # the best DIRCON plan meets the violation and speed bounds; the success
  # counts are held to the baseline exactly (README, "Planar walking").
  dircon_quick_tier_test(planar_biped_walk 600
                         "dircon.successes>=1"
                         "dircon.best.max_violation<1e-6"
                         "dircon.best.average_speed>=0.2999999")
  # The paper's 3D walking half cycle (§IV-C), quick tier (2 seeds, DIRCON):
  # both solve at the 1 m/s bound (README, "biped3d walking and halting").
  dircon_quick_tier_test(biped3d_walk 1800
                         "dircon.success_rate>=1"
                         "dircon.best.max_violation<1e-6"
                         "dircon.best.average_speed>=0.9999999")
  # The paper's climb (§IV-B, Fig. 6), quick tier (2 seeds, K = 6): both
  # solve, within 3 s, ending statically on the step (README, "The planar climb").
  dircon_quick_tier_test(planar_climb 600
                         "dircon.success_rate>=1"
                         "dircon.best.max_violation<1e-6"
                         "dircon.best.duration<=3")
  # The halt from the stored walk's mid-swing (paper Fig. 7), quick tier: seed 0
  # ends at rest, seed 1 is a recorded max_iterations failure at 1000
  # iterations (experiments/biped3d_halt.yaml).
  dircon_quick_tier_test(biped3d_halt 600
                         "dircon.successes>=1"
                         "dircon.best.max_violation<1e-6"
                         "dircon.best.duration<=0.476000001")
endif()

# The figure across an impact (paper_figures/plot_convergence_hybrid.py) on a
# synthetic table and on the stored full tier; skipped (77) without matplotlib.
add_test(NAME python_plot_convergence_hybrid
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence_hybrid.py ${DIRCON_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_hybrid_test)
set_tests_properties(python_plot_convergence_hybrid PROPERTIES SKIP_RETURN_CODE 77)

# `dircon inspect` on robots and URDF patterns, and on bad files (issue 23).
add_test(NAME dircon_inspect
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_inspect.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR})
