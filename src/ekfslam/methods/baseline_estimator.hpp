#pragma once
// `cv-rgbd`, `cv-icp`, `cv-rgbd-icp`, `cv-fast-icp`: OpenCV's rgbd odometry, frame to frame,
// composed from the first pose like `vro` (baseline/rgbd_odometry.hpp). A failed step keeps
// the previous pose (zero motion) and is flagged: vro_failed, vro_status "baseline_failed".

#include "ekfslam/baseline/rgbd_odometry.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::methods {

class BaselineEstimator : public pipeline::Estimator {
 public:
  /// `T_world_cam0` is the pose of the first frame. Throws ConfigError on an invalid
  /// configuration.
  BaselineEstimator(baseline::RgbdOdometryKind kind, const baseline::BaselineConfig& config,
                    const baseline::BaselineInput& input, const core::Pose& T_world_cam0);

  std::string name() const override { return baseline::method_name(odometry_.kind()); }
  pipeline::StepResult process(const io::Frame& frame) override;

 private:
  baseline::RgbdFrameOdometry odometry_;
  core::Pose T_world_cam_;
};

}  // namespace ekfslam::methods
