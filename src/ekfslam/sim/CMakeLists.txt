ekfslam_add_module(sim
  SOURCES wall_scene.cpp
  DEPS ekfslam::io ekfslam::camera ekfslam::core opencv_core)
