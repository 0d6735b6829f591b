ekfslam_add_test(test_loop
  SOURCES test_relative_pose_error.cpp test_pose_graph.cpp test_g2o_file.cpp
  DEPS ekfslam::loop ekfslam::core Ceres::ceres)
