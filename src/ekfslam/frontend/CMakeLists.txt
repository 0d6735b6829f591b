ekfslam_add_module(frontend
  SOURCES features.cpp feature_extractor.cpp descriptor_matching.cpp rigid_ransac.cpp
          bootstrap_covariance.cpp visual_range_odometry.cpp
          anisotropic_fit.cpp
  DEPS ekfslam::io ekfslam::camera ekfslam::core opencv_core opencv_imgproc opencv_features2d)
