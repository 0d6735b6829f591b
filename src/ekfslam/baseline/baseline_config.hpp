#pragma once
// The configuration of the OpenCV rgbd odometry baselines (rgbd_odometry.hpp): plain data,
// part of every configuration whether the baselines are built or not.

namespace ekfslam::baseline {

/// OpenCV's parameters that the baselines expose, with OpenCV's defaults.
struct BaselineConfig {
  /// Pixels deeper than this are ignored (cv-rgbd, cv-icp, cv-rgbd-icp).
  double max_depth_m = 4.0;
  /// Correspondences whose depths differ by more are rejected (all four).
  double max_depth_difference_m = 0.07;
  /// compute() fails when the motion of one step exceeds these (cv-rgbd, cv-icp,
  /// cv-rgbd-icp; FastICPOdometry has no such test).
  double max_translation_m = 0.15;
  double max_rotation_deg = 15.0;
};

}  // namespace ekfslam::baseline
