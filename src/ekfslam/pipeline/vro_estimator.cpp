#include "ekfslam/pipeline/vro_estimator.hpp"

#include "ekfslam/pipeline/step_from_vro.hpp"
#include "ekfslam/pipeline/world_pose_covariance.hpp"

namespace ekfslam::pipeline {

VroEstimator::VroEstimator(const frontend::VroConfig& config, const core::Pose& T_world_cam0,
                           std::uint64_t seed)
    : vro_(config), rng_(seed), T_world_cam_(T_world_cam0) {}

StepResult VroEstimator::process(const io::Frame& frame) {
  const frontend::VroResult vro = vro_.process(frame, rng_);
  // Dead reckoning; a failed step contributes zero motion with the failure covariance (SPEC
  // §8). The first frame (the given pose) and a repeated frame add nothing: the next step
  // measures the motion across a repeated one.
  if (vro.status != frontend::VroStatus::first_frame &&
      vro.status != frontend::VroStatus::frozen_frame) {
    P_ = propagate_pose_covariance(T_world_cam_, P_, vro.T_prev_cur, vro.covariance);
    T_world_cam_ = core::compose(T_world_cam_, vro.T_prev_cur);
  }
  StepResult step =
      step_from_vro(frame.timestamp, vro, vro_.current_features(), records_features());
  step.T_world_cam = T_world_cam_;
  step.pose_covariance = P_;
  return step;
}

}  // namespace ekfslam::pipeline
