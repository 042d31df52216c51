# Install and export the libraries so another CMake project can
#   find_package(edgetrack) and link edgetrack::control, edgetrack::data, ...
include(CMakePackageConfigHelpers)
get_property(targets GLOBAL PROPERTY EDGETRACK_EXPORTED_TARGETS)
install(TARGETS ${targets} EXPORT edgetrackTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir control data fusion perception)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/include)
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
set(cfgdir ${CMAKE_INSTALL_LIBDIR}/cmake/edgetrack)
install(EXPORT edgetrackTargets NAMESPACE edgetrack:: DESTINATION ${cfgdir})
# The build tree is usable as a package too (edgetrack_DIR=<build>).
export(EXPORT edgetrackTargets NAMESPACE edgetrack:: FILE ${CMAKE_BINARY_DIR}/edgetrackTargets.cmake)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/edgetrackConfig.cmake.in
  ${CMAKE_BINARY_DIR}/edgetrackConfig.cmake INSTALL_DESTINATION ${cfgdir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/edgetrackConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/edgetrackConfig.cmake
              ${CMAKE_BINARY_DIR}/edgetrackConfigVersion.cmake DESTINATION ${cfgdir})
