# The generic NLP layer below the transcription: terms bound to variable
# blocks (Problem), the exact Hessian of the Lagrangian, the Ipopt adapter and
# the project's one NLP status. Depends on multibody (the AD scalars) and
# common only.
add_library(dircon_nlp
  term.cpp
  problem.cpp
  hessian.cpp
  ipopt_solver.cpp)
target_include_directories(dircon_nlp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_nlp PUBLIC dircon_multibody Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
