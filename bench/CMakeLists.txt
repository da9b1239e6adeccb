# Google Benchmark programs; see bench/README.md for the measured tables.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dircon_all dircon_experiment_trajopt benchmark::benchmark)
  # The paper's problems come from experiments/*.yaml (experiment::loadTrajectoryProblem).
  target_compile_definitions(${name} PRIVATE DIRCON_SOURCE_DIR="${DIRCON_SOURCE_DIR}")
endforeach()
