# The baselines' configuration is plain data that the core's configuration holds (so that
# every YAML file reads the same with or without them): a header-only library of the core.
ekfslam_add_module(baseline_config HEADERS baseline_config.hpp)

# The OpenCV rgbd odometry baselines (opencv_contrib), fed the same frames as our VRO.
if(EKFSLAM_BUILD_BASELINES)
  ekfslam_add_module(baseline
    SOURCES rgbd_input.cpp rgbd_odometry.cpp
    HEADERS rgbd_input.hpp rgbd_odometry.hpp
    DEPS ekfslam::baseline_config ekfslam::frontend ekfslam::io ekfslam::camera ekfslam::core
         opencv_core opencv_imgproc opencv_calib3d opencv_rgbd
    COMPONENT baselines)
endif()
