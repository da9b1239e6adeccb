# Google Benchmark programs; see bench/README.md for the measured tables.
# Not in the default build (no test runs them; they cost about 100 CPU s of
# compile in CI): `cmake --build build --target benchmarks` or scripts/bench.sh.
add_custom_target(benchmarks)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${name} PRIVATE dircon_all dircon_experiment_trajopt benchmark::benchmark)
  # The paper's problems come from experiments/*.yaml (experiment::loadTrajectoryProblem).
  target_compile_definitions(${name} PRIVATE DIRCON_SOURCE_DIR="${DIRCON_SOURCE_DIR}")
  add_dependencies(benchmarks ${name})
endforeach()
