ekfslam_add_test(test_baseline SOURCES test_rgbd_input.cpp test_rgbd_odometry.cpp
  DEPS ekfslam::baseline ekfslam::sim)
