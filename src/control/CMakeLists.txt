# The QP feedback controller of §III-C (eq. 24) on the constrained TVLQR of
# src/lqr and the dense QP solver of src/qp. Depends on lqr, qp, trajectory
# and multibody only (the simulator is used in tests and examples, never here).
add_library(dircon_control qp_controller.cpp hybrid_tracker.cpp)
target_include_directories(dircon_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_control PUBLIC dircon_lqr dircon_qp dircon_trajectory dircon_multibody)
