# Reference implementations to check ours against: Simbody (multibody) and
# SUNDIALS IDA (high-accuracy constrained integration).
file(GLOB reference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(reference_sources)
  add_library(dircon_reference ${reference_sources})
  target_include_directories(dircon_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${Simbody_INCLUDE_DIR})
  target_link_libraries(dircon_reference PUBLIC dircon_multibody ${Simbody_LIBRARIES}
    SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
endif()
