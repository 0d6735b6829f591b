ekfslam_add_test(test_loop
  SOURCES test_relative_pose_error.cpp test_pose_graph.cpp test_g2o_file.cpp
          test_process_link.cpp test_chain_covariance.cpp test_keyframe.cpp test_loop_closure.cpp
          test_step_log.cpp
  DEPS ekfslam::loop ekfslam::core Ceres::ceres)
if(EKFSLAM_BUILD_SIM)
  ekfslam_add_test(test_loop_estimator
    SOURCES test_loop_closing_estimator.cpp test_twin_rooms_loop.cpp test_simulated_loop.cpp
    DEPS ekfslam::loop ekfslam::sim ekfslam::eval)
endif()
