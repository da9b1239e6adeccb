dircon_add_test(test_trajectory_first_order_hold test_first_order_hold.cpp LIBS dircon_trajectory)
dircon_add_test(test_trajectory_spline test_trajectory.cpp LIBS dircon_trajectory)
dircon_add_test(test_trajectory_plan test_plan_trajectory.cpp LIBS dircon_transcription dircon_reference dircon_lqr)
dircon_add_test(test_trajectory_file test_trajectory_file.cpp LIBS dircon_trajectory)
dircon_add_test(test_trajectory_plan_kinematics test_plan_kinematics.cpp LIBS dircon_trajectory)
dircon_add_test(test_trajectory_cost_of_transport test_cost_of_transport.cpp LIBS dircon_trajectory)

# The trajectory figure script (paper_figures/plot_trajectory.py) on the
# stored plans, drawn from what `dircon kinematics` computes (the dircon
# binary is its input); skipped (exit 77) if /usr/bin/python3 lacks
# matplotlib or python3-pil.
add_test(NAME python_plot_trajectory
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_trajectory.py ${DIRCON_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/plot_trajectory_test $<TARGET_FILE:dircon>)
set_tests_properties(python_plot_trajectory PROPERTIES SKIP_RETURN_CODE 77)
dircon_add_test(test_trajectory_audit test_audit.cpp LIBS dircon_trajectory)
dircon_add_test(test_trajectory_gait_metrics test_gait_metrics.cpp LIBS dircon_trajectory)
