dircon_add_test(test_sim test_sim.cpp LIBS dircon_sim)
