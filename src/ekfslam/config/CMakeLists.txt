ekfslam_add_module(config
  SOURCES config.cpp
  DEPS ekfslam::pipeline ekfslam::io yaml-cpp nlohmann_json::nlohmann_json)
