dircon_add_test(test_reference_ida test_ida_reference.cpp LIBS dircon_reference)
dircon_add_test(test_reference_ida_stepper test_ida_stepper.cpp LIBS dircon_reference)
dircon_add_test(test_reference_open_loop_check test_open_loop_check.cpp LIBS dircon_reference)

# Validation driver of the a-posteriori error estimate against the IDA replay
# (not a test; src/dircon/README.md has its table).
add_executable(validate_error_estimate validate_error_estimate.cpp)
target_link_libraries(validate_error_estimate PRIVATE dircon_reference dircon_transcription)
