# Helpers that give every target of ours the same standard and warning flags.
# Warnings are errors for our code only; third-party headers come in through imported
# targets (system includes), so their warnings do not stop the build.

function(ekfslam_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# ekfslam_add_module(<name> SOURCES <files...> DEPS <targets...>)
# Adds the static library ekfslam_<name> for src/ekfslam/<name>/.
function(ekfslam_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(ekfslam_${name} STATIC ${ARG_SOURCES})
  add_library(ekfslam::${name} ALIAS ekfslam_${name})
  target_include_directories(ekfslam_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ekfslam_${name} PUBLIC ${ARG_DEPS})
  ekfslam_set_warnings(ekfslam_${name})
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
