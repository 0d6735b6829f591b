ekfslam_add_module(eval
  SOURCES association.cpp error_stats.cpp ate.cpp rpe.cpp endpoint_error.cpp
          trajectory_metrics.cpp pose_nees.cpp trajectory_nees.cpp jump_count.cpp
  DEPS ekfslam::io ekfslam::core nlohmann_json::nlohmann_json)
