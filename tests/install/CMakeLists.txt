# `cmake --install` into a prefix inside the build directory, then the
# example project (examples/my_robot_project, a user's own project outside
# the suite's build) configured with find_package(dircon) against that
# prefix, built with one job, and run on its own robot; then the installed
# `dircon` runs the project's own experiment config on that robot, with the
# results in the project's directory. About a minute on the CI machine kind
# (mostly compiling the example), label "install".
if(TARGET dircon)
  add_test(NAME install_and_build_example
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_BINARY_DIR} ${DIRCON_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/install-test "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(install_and_build_example PROPERTIES TIMEOUT 600 LABELS install RUN_SERIAL TRUE)
endif()
