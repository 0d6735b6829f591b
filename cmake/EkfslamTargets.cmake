# Helpers that give every target of ours the same standard and warning flags, and install
# the modules with their headers. Warnings are errors for our code only; third-party headers
# come in through imported targets (system includes), so their warnings do not stop the build.

include(GNUInstallDirs)

function(ekfslam_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# ekfslam_add_module(<name> [SOURCES <files...>] [HEADERS <files...>] DEPS <targets...>
#                    [COMPONENT <component>] [EXPORT_NAME <export name>])
# Adds the library ekfslam_<name> for the folder it is called from (static; an INTERFACE
# library without SOURCES), ekfslam::<export name> (default <name>) in the build and in the
# installed package. It is
# installed with its headers (HEADERS, default every *.hpp of the folder) into
# include/ekfslam/<folder>/, in the export set of COMPONENT (default core: what
# find_package(ekfslam) always loads; see EkfslamPackage.cmake).
function(ekfslam_add_module name)
  cmake_parse_arguments(ARG "" "COMPONENT;EXPORT_NAME" "SOURCES;HEADERS;DEPS" ${ARGN})
  if(NOT ARG_COMPONENT)
    set(ARG_COMPONENT core)
  endif()
  if(NOT ARG_EXPORT_NAME)
    set(ARG_EXPORT_NAME ${name})
  endif()
  if(ARG_SOURCES)
    add_library(ekfslam_${name} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
    ekfslam_set_warnings(ekfslam_${name})
  else()
    add_library(ekfslam_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(ekfslam::${ARG_EXPORT_NAME} ALIAS ekfslam_${name})
  set_target_properties(ekfslam_${name} PROPERTIES EXPORT_NAME ${ARG_EXPORT_NAME})
  target_include_directories(ekfslam_${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ekfslam_${name} ${scope} ${ARG_DEPS})
  ekfslam_install_module(ekfslam_${name} ${ARG_COMPONENT} "${ARG_HEADERS}")
endfunction()

# Installs `target` into the export set of `component` with `headers` (default every *.hpp
# of the current source folder) under include/ekfslam/<folder>/.
function(ekfslam_install_module target component headers)
  if(NOT headers)
    file(GLOB headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
         ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  endif()
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  install(TARGETS ${target} EXPORT ekfslam_${component}_targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ekfslam/${folder})
  set_property(GLOBAL APPEND PROPERTY EKFSLAM_COMPONENTS ${component})
endfunction()

# ekfslam_add_test(<name> SOURCES <files...> DEPS <targets...>)
# Adds a GoogleTest executable whose tests ctest discovers one by one.
function(ekfslam_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} ekfslam_test_support GTest::gtest_main)
  ekfslam_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "EKFSLAM_DATA_DIR=${EKFSLAM_DATA_DIR}")
endfunction()
