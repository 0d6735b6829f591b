ekfslam_add_test(test_eval
  SOURCES test_association.cpp test_ate.cpp test_rpe.cpp test_endpoint_error.cpp
          test_trajectory_metrics.cpp test_pose_nees.cpp test_trajectory_nees.cpp
          test_jump_count.cpp
  DEPS ekfslam::eval)
