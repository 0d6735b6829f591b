#pragma once
// A filter process of `ekf` / `ekf-fr` as it ends (SPEC §5 reset, §8 restart): loop closure
// links the keyframes on either side of it through its last pose (loop/process_link.hpp,
// docs/loop_closure.md). The estimator hands one to its observer
// (EkfSlamEstimator::set_process_observer) just before a new process replaces it;
// EkfSlamEstimator::current_process() is the one still running.

#include <functional>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

struct FilterProcess {
  core::Pose T_world_anchor;  ///< where the process started (it treats this pose as exact)
  /// Its pose estimate when it ended, and that pose's 7×7 block of P over [r, q]: the
  /// uncertainty relative to the anchor, in world axes.
  core::Pose T_world_cam;
  Mat7 pose_covariance = Mat7::Zero();
  std::vector<MapFeature> features;   ///< its map: world points, 3×3 covariances
  frontend::Descriptors descriptors;  ///< row i describes features[i]
};

using FilterProcessObserver = std::function<void(const FilterProcess&)>;

}  // namespace ekfslam::pipeline
