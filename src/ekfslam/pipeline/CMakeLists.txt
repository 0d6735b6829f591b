ekfslam_add_module(pipeline
  SOURCES estimator.cpp vro_estimator.cpp ekf_slam.cpp run_sequence.cpp run_writer.cpp
          world_pose_covariance.cpp odometry_check.cpp map_features.cpp
          filter_process.cpp shared_odometry.cpp map_descriptor.cpp
  DEPS ekfslam::filter ekfslam::frontend ekfslam::baseline_config ekfslam::loop_config ekfslam::io ekfslam::core
       nlohmann_json::nlohmann_json)
