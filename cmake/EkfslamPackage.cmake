# The installed package: `cmake --install build --prefix P` puts the libraries into P/lib,
# the headers into P/include/ekfslam/ and P/lib/cmake/ekfslam/ekfslamConfig.cmake, so that a
# downstream project does
#   find_package(ekfslam REQUIRED)            # or COMPONENTS baselines sim tools
#   target_link_libraries(app PRIVATE ekfslam::ekfslam)
# One export set per component (ekfslam_add_module's COMPONENT): core, and those built.

include(CMakePackageConfigHelpers)

set(EKFSLAM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ekfslam)
get_property(components GLOBAL PROPERTY EKFSLAM_COMPONENTS)
list(REMOVE_DUPLICATES components)
foreach(component IN LISTS components)
  install(EXPORT ekfslam_${component}_targets NAMESPACE ekfslam::
          FILE ekfslam_${component}_targets.cmake DESTINATION ${EKFSLAM_INSTALL_CMAKEDIR})
endforeach()
list(REMOVE_ITEM components core)
set(EKFSLAM_OPTIONAL_COMPONENTS ${components})

configure_package_config_file(cmake/ekfslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ekfslamConfig.cmake INSTALL_DESTINATION ${EKFSLAM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ekfslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ekfslamConfig.cmake
              ${PROJECT_BINARY_DIR}/ekfslamConfigVersion.cmake
        DESTINATION ${EKFSLAM_INSTALL_CMAKEDIR})
