ekfslam_add_module(camera
  SOURCES pinhole_camera.cpp
  DEPS ekfslam::core)
