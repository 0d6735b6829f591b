add_library(ekfslam_test_support STATIC support/test_data.cpp)
target_include_directories(ekfslam_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ekfslam_test_support PUBLIC Eigen3::Eigen GTest::gtest)
target_compile_definitions(ekfslam_test_support
  PRIVATE EKFSLAM_DEFAULT_DATA_DIR="${EKFSLAM_DATA_DIR}")
ekfslam_set_warnings(ekfslam_test_support)

add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(config)
add_subdirectory(apps)
