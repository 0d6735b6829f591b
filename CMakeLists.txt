cmake_minimum_required(VERSION 3.22)
project(ekfslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EKFSLAM_BUILD_TESTS "Build the unit tests" ON)
set(EKFSLAM_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data"
    CACHE PATH "Recorded sequences read by tests and benchmarks (read in place, never copied)")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d videoio)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(embree 3 REQUIRED)

include(cmake/EkfslamTargets.cmake)

add_subdirectory(src/ekfslam)
add_subdirectory(apps)

if(EKFSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
