# Dense convex QP solver (Goldfarb–Idnani dual active set) for the QP
# controller of §III-C; depends on Eigen and src/common only.
add_library(dircon_qp problem.cpp goldfarb_idnani.cpp solver.cpp)
target_include_directories(dircon_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_qp PUBLIC Eigen3::Eigen)
