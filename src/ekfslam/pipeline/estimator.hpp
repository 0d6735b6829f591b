#pragma once
// The estimators (vro, ekf, ekf-fr, baselines) behind one interface: one call per frame,
// returning the pose estimate and the step's diagnostics.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::pipeline {

/// Milliseconds spent per named stage of one step, in the order the stages ran.
using StageTimes = std::vector<std::pair<std::string, double>>;

struct StepResult {
  double timestamp = 0.0;
  core::Pose T_world_cam;
  /// Covariance of [r, q] (7×7) where the method has one.
  std::optional<Mat7> pose_covariance;
  // Visual-range odometry of this step.
  bool vro_failed = false;
  std::string vro_status;
  std::size_t keypoints = 0;
  std::size_t matches = 0;
  std::size_t inliers = 0;
  StageTimes ms_per_stage;

  double total_ms() const;
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// The method's name as `ekfslam run --method` spells it.
  virtual std::string name() const = 0;
  /// Processes the next frame of the sequence.
  virtual StepResult process(const io::Frame& frame) = 0;
};

}  // namespace ekfslam::pipeline
