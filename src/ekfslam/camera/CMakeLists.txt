ekfslam_add_module(camera
  SOURCES pinhole_camera.cpp point_noise.cpp
  DEPS ekfslam::core)
