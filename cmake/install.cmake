# `cmake --install <build> [--prefix P]` installs the suite for use outside
# the source tree:
#   P/include/dircon/<folder>/*.h       the headers (#include "multibody/model.h")
#   P/lib/libdircon_*.a                 the libraries
#   P/lib/cmake/dircon/                 the package: find_package(dircon) gives
#                                       dircon::multibody, dircon::trajectory, dircon::nlp, dircon::integration, dircon::qp,
#                                       dircon::lqr, dircon::control, dircon::transcription, dircon::reference,
#                                       dircon::sim, dircon::experiment, dircon::all
#   P/bin/dircon                        the experiment program
#   P/share/dircon/robots/, experiments/   the suite's robots and configs (an
#                                       installed dircon finds them there)
# examples/my_robot_project is a user project built against such a prefix
# (CTest test install_and_build_example).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DIRCON_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dircon)
set(DIRCON_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dircon)
get_filename_component(dircon_src_dir "${PROJECT_SOURCE_DIR}/src" REALPATH)

# The targets name the source tree in their usage requirements (include
# directory src/, DIRCON_ROBOTS_DIR); for the installed package those become
# the installed headers and robots.
function(dircon_make_installable target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(dirs)
    set(fixed "")
    foreach(d IN LISTS dirs)
      get_filename_component(real "${d}" REALPATH)
      if(real STREQUAL dircon_src_dir)
        list(APPEND fixed "$<BUILD_INTERFACE:${d}>" "$<INSTALL_INTERFACE:${DIRCON_INSTALL_INCLUDEDIR}>")
      else()
        list(APPEND fixed "${d}")
      endif()
    endforeach()
    list(REMOVE_DUPLICATES fixed)
    set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${fixed}")
  endif()
  get_target_property(defs ${target} INTERFACE_COMPILE_DEFINITIONS)
  if(defs)
    set(fixed "")
    foreach(def IN LISTS defs)
      if(def MATCHES "^DIRCON_ROBOTS_DIR=")
        list(APPEND fixed "$<BUILD_INTERFACE:${def}>"
             "$<INSTALL_INTERFACE:DIRCON_ROBOTS_DIR=\"$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/dircon/robots\">")
      else()
        list(APPEND fixed "${def}")
      endif()
    endforeach()
    set_target_properties(${target} PROPERTIES INTERFACE_COMPILE_DEFINITIONS "${fixed}")
  endif()
endfunction()

set(dircon_installed_targets "")
foreach(pair multibody:dircon_multibody trajectory:dircon_trajectory nlp:dircon_nlp integration:dircon_integration qp:dircon_qp
             transcription:dircon_transcription reference:dircon_reference
             sim:dircon_sim lqr:dircon_lqr control:dircon_control experiment:dircon_experiment all:dircon_all)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 export_name)
  list(GET pair 1 target)
  dircon_make_installable(${target} ${export_name})
  list(APPEND dircon_installed_targets ${target})
endforeach()

install(TARGETS ${dircon_installed_targets} EXPORT dirconTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${DIRCON_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(EXPORT dirconTargets NAMESPACE dircon:: DESTINATION ${DIRCON_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dirconConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dirconConfig.cmake
                              INSTALL_DESTINATION ${DIRCON_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dirconConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dirconConfig.cmake ${PROJECT_BINARY_DIR}/dirconConfigVersion.cmake
        DESTINATION ${DIRCON_INSTALL_CMAKEDIR})

install(TARGETS dircon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dircon/robots
        PATTERN "*.py" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dircon/experiments)
