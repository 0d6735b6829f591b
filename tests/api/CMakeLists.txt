ekfslam_add_test(test_api SOURCES test_result_from_step.cpp test_slam.cpp test_slam_inputs.cpp
  DEPS ekfslam::ekfslam)
target_compile_definitions(test_api PRIVATE EKFSLAM_PROJECT_VERSION="${PROJECT_VERSION}")
