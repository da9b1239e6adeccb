# One library per concern; dependencies point one way:
# multibody -> trajectory -> transcription -> lqr -> control, with nlp/ below the
# transcription (multibody only), qp/ below control (Eigen only), integration/
# (the IDA stepper, multibody only) below reference/ and sim/, which are beside.
# urdfdom parses with TinyXML and logs through console_bridge; the loader uses
# both directly (raw <limit> attributes, urdfdom's reasons in the error text).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
add_library(dircon_multibody
  multibody/model_loader.cpp
  multibody/model_file.cpp
  multibody/urdf_parse.cpp
  multibody/constraints.cpp
  multibody/derivatives.cpp
  multibody/rnea_derivatives.cpp
  multibody/constraint_derivatives.cpp
  multibody/analytic_derivatives.cpp
  multibody/linearization.cpp
  multibody/kkt.cpp
  multibody/mirror.cpp
  multibody/impact_map.cpp
  multibody/instantiations_double.cpp
  multibody/instantiations_ad.cpp)
target_include_directories(dircon_multibody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dircon_multibody PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} PkgConfig::TINYXML PkgConfig::CONSOLE_BRIDGE yaml-cpp)
target_compile_definitions(dircon_multibody PUBLIC DIRCON_ROBOTS_DIR="${DIRCON_ROBOTS_DIR}")

# Every module is required: a missing folder is a configure error, never a
# silently smaller build.
foreach(sub trajectory nlp integration qp reference sim transcription lqr control experiment)
  add_subdirectory(${sub})
endforeach()

# Convenience target for tools, benchmarks and examples.
add_library(dircon_all INTERFACE)
target_link_libraries(dircon_all INTERFACE dircon_multibody dircon_trajectory dircon_nlp dircon_integration dircon_qp
  dircon_reference dircon_sim dircon_transcription dircon_lqr dircon_control dircon_experiment)
