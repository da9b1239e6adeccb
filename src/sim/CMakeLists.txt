# Hybrid rigid-contact simulator (issue 8): contact modes, impacts and the
# event loop around integration::IdaStepper. Depends on multibody,
# integration and qp (the redundant-contact force choice) only (never on the
# transcription, lqr, control or reference: no Simbody).
add_library(dircon_sim contact.cpp fall_detector.cpp force_distribution.cpp simulator.cpp standing_pd.cpp)
target_include_directories(dircon_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_sim PUBLIC dircon_integration dircon_qp dircon_multibody)
