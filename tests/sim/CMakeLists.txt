# test_sim also checks the simulator against Simbody (reference::SimbodyModel),
# so it links the oracles; the other two link the simulator alone.
dircon_add_test(test_sim test_sim.cpp LIBS dircon_sim dircon_reference)
dircon_add_test(test_sim_spatial test_sim_spatial.cpp LIBS dircon_sim)
dircon_add_test(test_fall_detector test_fall_detector.cpp LIBS dircon_sim)
# The simulator does not link Simbody (issue 22): a program linking
# dircon_sim alone has no libSimTK* among its shared libraries.
add_test(NAME sim_links_without_simbody
         COMMAND sh -c "ldd \"$1\" > \"$2\" && ! grep -i simtk \"$2\"" sh $<TARGET_FILE:test_fall_detector>
                 ${CMAKE_CURRENT_BINARY_DIR}/test_fall_detector.ldd.txt)
