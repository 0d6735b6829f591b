ekfslam_add_test(test_filter
  SOURCES test_models.cpp test_state_operations.cpp test_ekf_update.cpp
          test_covariance_health.cpp test_nees.cpp test_nees_moving.cpp
          test_individual_compatibility.cpp test_filter_ransac.cpp
          test_consistency_monitor.cpp test_map_management.cpp
          test_range_update.cpp test_landmark_drift.cpp test_iterated_update.cpp
  DEPS ekfslam::filter ekfslam::eval)
