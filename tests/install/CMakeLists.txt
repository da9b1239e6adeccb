# `cmake --install` into a prefix inside the build directory, then the
# example project (examples/my_robot_project, a user's own project outside
# the suite's build) configured with find_package(dircon) against that
# prefix, built with one job, and run on its own robot; then the installed
# `dircon` runs the project's own experiment config on that robot, with the
# results in the project's directory. About a minute on the CI machine kind
# (mostly compiling the example), label "install".
# In a sanitizer build (scripts/sanitize.sh) the installed libraries are
# instrumented, so the user's project is configured with the same build type
# and flags, as a user linking against such an install would have to.
set(_consumer_args "")
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(_consumer_args "-DCMAKE_BUILD_TYPE=Sanitize" "-DCMAKE_CXX_FLAGS_SANITIZE=${CMAKE_CXX_FLAGS_SANITIZE}"
                     "-DCMAKE_EXE_LINKER_FLAGS_SANITIZE=${CMAKE_EXE_LINKER_FLAGS_SANITIZE}")
endif()
add_test(NAME install_and_build_example
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_BINARY_DIR} ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/install-test "${CMAKE_CXX_COMPILER_LAUNCHER}" ${_consumer_args})
set_tests_properties(install_and_build_example PROPERTIES TIMEOUT 600 LABELS install RUN_SERIAL TRUE)
