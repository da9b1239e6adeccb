# Examples built and run with the suite (CTest label "example"). They use the
# libraries from the build tree. examples/my_robot_project is not built here:
# it is a user's own project built against an installed suite
# (tests/install, CTest test install_and_build_example).

# Closed loop (issue 8): the four-bar tracks a DIRCON plan through the
# constrained TVLQR and the QP controller against the hybrid simulator.
add_executable(four_bar_tracking closed_loop/four_bar_tracking.cpp)
target_link_libraries(four_bar_tracking PRIVATE dircon_control dircon_sim dircon_transcription)
if(DIRCON_BUILD_TESTS)
  add_test(NAME example_four_bar_tracking COMMAND four_bar_tracking)
  set_tests_properties(example_four_bar_tracking PROPERTIES TIMEOUT 120 LABELS example)
endif()
