ekfslam_add_test(test_core
  SOURCES test_quaternion.cpp test_pose.cpp test_pose_error.cpp test_rigid_fit.cpp
          test_chi_square.cpp test_binomial.cpp test_random.cpp test_process_memory.cpp
          test_progress.cpp
  DEPS ekfslam::core)
