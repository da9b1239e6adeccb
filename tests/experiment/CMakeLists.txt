dircon_add_test(test_experiment_framework test_config.cpp test_runner.cpp test_baseline.cpp test_workflow.cpp
                test_staging.cpp LIBS dircon_experiment)

# The convergence figure script on a synthetic table (matplotlib is a
# declared dependency: a missing one fails this test).
add_test(NAME python_plot_convergence
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence.py
          ${DIRCON_SOURCE_DIR}/paper_figures/plot_convergence.py ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_test)

# The figure across an impact (paper_figures/plot_convergence_hybrid.py) on a
# synthetic table and on the stored full tier; skipped (77) without matplotlib.
add_test(NAME python_plot_convergence_hybrid
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_convergence_hybrid.py ${DIRCON_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/plot_convergence_hybrid_test)
set_tests_properties(python_plot_convergence_hybrid PROPERTIES SKIP_RETURN_CODE 77)
