# Equality-constrained time-varying LQR (paper §III-B) along a plan, with
# SUNDIALS CVODE. SUNDIALS is linked STATICALLY, as in src/integration (Simbody
# exports old copies of SUNDIALS symbols; see src/integration/CMakeLists.txt).
add_library(dircon_lqr status.cpp weights.cpp mode_linearization.cpp matrix_hermite.cpp tvlqr.cpp jump_linearization.cpp
  hybrid_tvlqr.cpp)
target_include_directories(dircon_lqr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_lqr PUBLIC dircon_multibody dircon_trajectory
  SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunnonlinsolfixedpoint_static)
