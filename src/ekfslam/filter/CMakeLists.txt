ekfslam_add_module(filter
  SOURCES ekf_state.cpp motion_model.cpp observation_model.cpp feature_initialization.cpp
          state_operations.cpp ekf_update.cpp covariance_health.cpp
  DEPS ekfslam::camera ekfslam::core)
