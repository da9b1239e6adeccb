dircon_add_test(test_reference_ida test_ida_reference.cpp LIBS dircon_reference)
dircon_add_test(test_reference_open_loop_check test_open_loop_check.cpp LIBS dircon_reference dircon_transcription)

# Validation driver of the a-posteriori error estimate against the IDA replay
# (not a test; src/transcription/README.md has its table).
# Not a test and not in the default build (CI time): cmake --build build --target validate_error_estimate
add_executable(validate_error_estimate EXCLUDE_FROM_ALL validate_error_estimate.cpp)
target_link_libraries(validate_error_estimate PRIVATE dircon_reference dircon_transcription)
