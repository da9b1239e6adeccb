# Experiment-matrix framework (config, registry, runner, provenance,
# baselines) and the `dircon` command-line program.

add_library(dircon_experiment
  config.cpp run_context.cpp registry.cpp files.cpp provenance.cpp runner.cpp baseline.cpp cli.cpp
  memory_budget.cpp build_info.cpp worker_pool.cpp inspect.cpp
  campaign.cpp
  slurm.cpp)
target_include_directories(dircon_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_experiment PUBLIC dircon_multibody dircon_trajectory yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen
                      PRIVATE OpenSSL::Crypto)

# Versions for provenance.json that no header states (see provenance.cpp).
pkg_check_modules(DIRCON_URDFDOM_PC QUIET urdfdom)
find_package(urdfdom_headers QUIET)
target_compile_definitions(dircon_experiment PRIVATE
  DIRCON_SOURCE_DIR="${DIRCON_SOURCE_DIR}"
  DIRCON_SIMBODY_VERSION="${Simbody_VERSION}"
  DIRCON_URDFDOM_VERSION="${DIRCON_URDFDOM_PC_VERSION}"
  DIRCON_URDFDOM_HEADERS_VERSION="${urdfdom_headers_VERSION}"
  DIRCON_YAMLCPP_VERSION="${yaml-cpp_VERSION}"
  DIRCON_IPOPT_PKG_VERSION="${IPOPT_VERSION}"
  DIRCON_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}"
  DIRCON_COMPILER_VERSION="${CMAKE_CXX_COMPILER_VERSION}"
  DIRCON_BUILD_TYPE="$<CONFIG>")
# Header-only version macros of Ipopt (coin/IpoptConfig.h) and SUNDIALS
# (sundials/sundials_config.h): include paths only, no linking.
target_include_directories(dircon_experiment PRIVATE
  $<TARGET_PROPERTY:PkgConfig::IPOPT,INTERFACE_INCLUDE_DIRECTORIES>)

# The CLI. Experiments plug in by adding src/experiment/<x>_experiment.cpp or
# convergence_*.cpp; they are compiled into the executable itself (not a
# static library) so their static registration objects are always linked.
file(GLOB dircon_experiment_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_experiment.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/convergence_*.cpp)
add_executable(dircon main.cpp ${dircon_experiment_sources})
target_link_libraries(dircon PRIVATE dircon_experiment)
# The trajectory-optimisation experiment's config and sub-runs
# (trajectory_config.h), a library so that the tests can use them. Named
# trajopt, not trajectory: it is the experiment of trajectory *optimisation*
# (plans by the transcriptions, their audits, refinement and replay), built
# on dircon_transcription, not a wrapper of the trajectory module. (The
# worker pool is in dircon_experiment: the staging directories' signal
# handler kills the workers.)
add_library(dircon_experiment_trajopt trajectory_config.cpp trajectory_size.cpp trajectory_subrun.cpp speed_sweep.cpp
            audit_config.cpp plan_audit.cpp plan_accuracy.cpp plan_source.cpp kinematics_command.cpp gait_config.cpp plan_gait.cpp
            refinement_config.cpp trajectory_refinement.cpp)
target_link_libraries(dircon_experiment_trajopt PUBLIC dircon_experiment dircon_transcription dircon_reference)
target_link_libraries(dircon PRIVATE dircon_experiment_trajopt dircon_transcription dircon_reference)
# The closed-loop tracking experiment's parts (issue 19): the mirrored gait,
# the closed loop under qp / tvlqr / open_loop, its metrics.
add_library(dircon_experiment_tracking
  mirrored_gait.cpp
  closed_loop.cpp
  tracking_metrics.cpp
  tracking_config.cpp
  tangent_perturbation.cpp
)
target_link_libraries(dircon_experiment_tracking PUBLIC dircon_experiment_trajopt dircon_control dircon_sim dircon_lqr)
target_link_libraries(dircon PRIVATE dircon_experiment_tracking)

# The commit the program was built from, compiled in (provenance "build").
set(DIRCON_BUILD_INFO_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/dircon_build_info.h)
add_custom_target(dircon_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${DIRCON_SOURCE_DIR} -DOUTPUT=${DIRCON_BUILD_INFO_HEADER}
          -P ${DIRCON_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${DIRCON_BUILD_INFO_HEADER}
  COMMENT "Recording the source tree's git state for provenance")
add_dependencies(dircon_experiment dircon_build_info)
target_include_directories(dircon_experiment PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
