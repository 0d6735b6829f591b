ekfslam_add_module(config
  SOURCES config.cpp
  DEPS ekfslam::io yaml-cpp)
