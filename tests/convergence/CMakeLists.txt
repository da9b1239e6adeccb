# Each tier of the convergence-order experiment, checked against its stored
# baseline, with the order assertions on the constrained systems.
add_test(NAME convergence_order_quick_tier
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tier.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/results-quick quick convergence_order.quick.json
                 pendulum_maximal four_bar)
# The full tier takes about 10 s on the CI machine kind, so CI runs it too.
add_test(NAME convergence_order_full_tier
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tier.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/results-full full convergence_order.json
                 pendulum_maximal four_bar planar_biped_double_support)
set_tests_properties(convergence_order_quick_tier convergence_order_full_tier PROPERTIES TIMEOUT 900)
add_test(NAME convergence_order_bad_configs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_configs.sh $<TARGET_FILE:dircon> ${DIRCON_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/bad-configs)
