# The feature types (Descriptors, Keypoint, FrameFeatures, Match) form their own OpenCV-free
# library, so that filter/ can match descriptors without linking OpenCV.
ekfslam_add_module(feature_types
  SOURCES features.cpp
  HEADERS features.hpp
  DEPS ekfslam::camera ekfslam::core)

ekfslam_add_module(frontend
  SOURCES feature_extractor.cpp descriptor_matching.cpp rigid_ransac.cpp
          bootstrap_covariance.cpp visual_range_odometry.cpp anisotropic_fit.cpp
          usable_pixels.cpp depth_edge.cpp residual_window.cpp keypoint_noise.cpp keypoint_drift.cpp
          range_noise.cpp
          range_sampling.cpp range_compensation.cpp guided_matching.cpp
  HEADERS feature_extractor.hpp rigid_ransac.hpp visual_range_odometry.hpp anisotropic_fit.hpp
          usable_pixels.hpp depth_edge.hpp residual_window.hpp keypoint_noise.hpp keypoint_drift.hpp
          range_noise.hpp
          range_sampling.hpp range_compensation.hpp guided_matching.hpp
  DEPS ekfslam::feature_types ekfslam::io ekfslam::camera ekfslam::core
       opencv_core opencv_imgproc opencv_features2d)
