# The trajectory-optimisation transcriptions (DIRCON and baselines), NLPs of
# src/nlp solved with Ipopt.
add_library(dircon_transcription transcription.cpp forward_prediction.cpp
             fast_jacobians.cpp term_jacobians.cpp term_hessians.cpp segment_hessians.cpp manifold_check.cpp plan_trajectory.cpp
             initial_guess.cpp periodic.cpp error_estimate.cpp gait_bounds.cpp mesh_refinement.cpp)
target_include_directories(dircon_transcription PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_transcription PUBLIC dircon_nlp dircon_multibody dircon_trajectory)
# Error-driven mesh refinement with continuation (issue 18; mesh_refinement.h).
target_sources(dircon_transcription PRIVATE mesh_refinement.cpp)
