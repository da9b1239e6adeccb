# The quick tier of each experiment, checked against its stored baseline.
if(TARGET dircon)
  add_test(NAME convergence_order_quick_tier
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_quick_tier.sh $<TARGET_FILE:dircon>
                   ${DIRCON_SOURCE_DIR} ${CMAKE_BINARY_DIR}/results-quick)
  set_tests_properties(convergence_order_quick_tier PROPERTIES TIMEOUT 900)
endif()
