ekfslam_add_module(pipeline
  SOURCES estimator.cpp vro_estimator.cpp run_sequence.cpp run_writer.cpp
  DEPS ekfslam::frontend ekfslam::io ekfslam::core nlohmann_json::nlohmann_json)
