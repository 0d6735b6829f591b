cmake_minimum_required(VERSION 3.22)
project(ekfslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The installed static libraries may be linked into shared objects (the Python module).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CMakeDependentOption)
include(cmake/EkfslamSanitizers.cmake)
include(cmake/EkfslamOptions.cmake)
include(cmake/EkfslamDependencies.cmake)
include(cmake/EkfslamTargets.cmake)

set(EKFSLAM_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data"
    CACHE PATH "Recorded sequences read by tests and benchmarks (read in place, never copied)")

add_subdirectory(src/ekfslam)
if(EKFSLAM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EKFSLAM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(EKFSLAM_BUILD_TESTS OR EKFSLAM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(EKFSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EKFSLAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/EkfslamPackage.cmake)
