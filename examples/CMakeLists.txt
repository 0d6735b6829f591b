# The examples, built against an installed ekfslam (not part of the main build):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<ekfslam's install prefix>
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.22)
project(ekfslam_examples LANGUAGES CXX)

find_package(ekfslam 0.1 REQUIRED)

add_executable(run_dataset run_dataset.cpp)
target_compile_features(run_dataset PRIVATE cxx_std_20)
target_link_libraries(run_dataset PRIVATE ekfslam::ekfslam)
