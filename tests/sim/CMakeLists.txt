dircon_add_test(test_sim test_sim.cpp LIBS dircon_sim)
dircon_add_test(test_sim_spatial test_sim_spatial.cpp LIBS dircon_sim)
dircon_add_test(test_fall_detector test_fall_detector.cpp LIBS dircon_sim)
