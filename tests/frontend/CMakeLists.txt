ekfslam_add_test(test_frontend_geometry
  SOURCES test_rigid_ransac.cpp test_bootstrap_covariance.cpp test_anisotropic_fit.cpp
  DEPS ekfslam::frontend)
ekfslam_add_test(test_frontend_features
  SOURCES test_descriptors.cpp test_feature_extractor.cpp test_descriptor_matching.cpp
          test_depth_edge.cpp test_keypoint_noise.cpp test_keypoint_drift.cpp test_range_noise.cpp
          test_range_sampling.cpp
          test_range_compensation.cpp
          test_guided_matching.cpp
  DEPS ekfslam::frontend)
if(EKFSLAM_BUILD_SIM)
  ekfslam_add_test(test_vro SOURCES test_visual_range_odometry.cpp DEPS ekfslam::frontend ekfslam::sim)
endif()
