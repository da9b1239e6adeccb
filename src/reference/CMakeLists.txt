# The oracles, reference implementations to check ours against: Simbody
# (multibody), the SUNDIALS IDA reference integration and the plan's
# open-loop replay on it.
add_library(dircon_reference ida_reference.cpp open_loop_check.cpp simbody_model.cpp)
target_include_directories(dircon_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${Simbody_INCLUDE_DIR})
# SUNDIALS is linked STATICALLY and BEFORE Simbody: libSimTKmath exports its
# own bundled pre-6.0 copies of the N_V* serial-vector functions (CPodes), and
# with the shared SUNDIALS 6.4 those would be bound first at run time (IDA then
# fails with nonsense vectors, e.g. SUNLinSol_Dense returns NULL). Static
# archives placed first resolve every SUNDIALS symbol inside the executable.
# dircon_integration brings them (src/integration/CMakeLists.txt); they are
# named again here so that they stay before ${Simbody_LIBRARIES} on the line.
target_link_libraries(dircon_reference PUBLIC dircon_integration dircon_multibody dircon_trajectory
  SUNDIALS::ida_static SUNDIALS::nvecserial_static SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static
  ${Simbody_LIBRARIES})
