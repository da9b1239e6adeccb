# The restartable SUNDIALS IDA stepper of one contact mode (ida_stepper.h),
# the simulator's integrator and the IDA reference's. Depends on multibody
# and common only; no Simbody.
# SUNDIALS is linked STATICALLY: libSimTKmath (Simbody, linked by
# dircon_reference) exports its own bundled pre-6.0 copies of the N_V*
# serial-vector functions (CPodes), and with the shared SUNDIALS 6.4 those
# would be bound first at run time in a program that also links Simbody (IDA
# then fails with nonsense vectors, e.g. SUNLinSol_Dense returns NULL). Static
# archives resolve every SUNDIALS symbol inside the executable; a target that
# links both keeps them before Simbody on its link line
# (src/reference/CMakeLists.txt).
add_library(dircon_integration ida_stepper.cpp)
target_include_directories(dircon_integration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dircon_integration PUBLIC dircon_multibody
  SUNDIALS::ida_static SUNDIALS::nvecserial_static SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static)
