ekfslam_add_module(filter
  SOURCES ekf_state.cpp motion_model.cpp observation_model.cpp feature_initialization.cpp
          state_operations.cpp ekf_update.cpp covariance_health.cpp
          individual_compatibility.cpp filter_ransac.cpp
          consistency_monitor.cpp map_management.cpp range_update.cpp reference_pose.cpp
          landmark_drift.cpp
  DEPS ekfslam::feature_types ekfslam::camera ekfslam::core)
