#pragma once
// Configuration of the estimators as a whole.

#include "ekfslam/baseline/baseline_config.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/loop/loop_config.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"

namespace ekfslam::pipeline {

struct PipelineConfig {
  /// Camera pitch on the robot [deg], used for the first pose when the dataset has no
  /// ground truth (SPEC §1): q0 = rotation about the camera's x axis by this angle, so
  /// −30 points the optical axis 30° below the horizon (world Y down). 0 = identity.
  double mounting_tilt_deg = 0.0;
  /// Timestamps within this many seconds associate a frame with a ground-truth pose.
  double max_time_difference_s = 0.02;
};

/// Everything an estimator needs to be built.
struct MethodConfig {
  frontend::VroConfig vro;
  EkfSlamConfig ekf;
  baseline::BaselineConfig baseline;
  /// ekf-fr-lc only (used when loop closure is built).
  loop::LoopClosureConfig loop;
  PipelineConfig pipeline;
};

}  // namespace ekfslam::pipeline
