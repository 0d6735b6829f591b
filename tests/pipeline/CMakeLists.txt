ekfslam_add_test(test_pipeline SOURCES test_run_sequence.cpp test_ekf_slam.cpp
  test_world_pose_covariance.cpp test_ekf_few_matches.cpp test_odometry_check.cpp
  test_measured_pixel_noise.cpp test_shared_odometry.cpp test_map_descriptor.cpp
  DEPS ekfslam::pipeline ekfslam::eval ekfslam::sim)
