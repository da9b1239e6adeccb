# The IDA stepper (src/integration) on its own.
dircon_add_test(test_integration_ida_stepper test_ida_stepper.cpp LIBS dircon_integration)
