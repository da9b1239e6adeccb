# Hybrid rigid-contact simulator (issue 8): contact modes, impacts and the
# event loop around reference::IdaStepper. Depends on multibody, reference
# and qp (the redundant-contact force choice) only (never on dircon, lqr or
# control).
add_library(dircon_sim contact.cpp fall_detector.cpp force_distribution.cpp simulator.cpp standing_pd.cpp)
target_include_directories(dircon_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_sim PUBLIC dircon_reference dircon_qp dircon_multibody)
