# The OpenCV rgbd odometry baselines (opencv_contrib), fed the same frames as our VRO.
ekfslam_add_module(baseline
  SOURCES rgbd_input.cpp rgbd_odometry.cpp
  DEPS ekfslam::frontend ekfslam::io ekfslam::camera ekfslam::core
       opencv_core opencv_imgproc opencv_calib3d opencv_rgbd)
