#include "ekfslam/pipeline/vro_estimator.hpp"

#include "ekfslam/pipeline/step_from_vro.hpp"

namespace ekfslam::pipeline {

VroEstimator::VroEstimator(const frontend::VroConfig& config, const core::Pose& T_world_cam0,
                           std::uint64_t seed)
    : vro_(config), rng_(seed), T_world_cam_(T_world_cam0) {}

StepResult VroEstimator::process(const io::Frame& frame) {
  const frontend::VroResult vro = vro_.process(frame, rng_);
  // Dead reckoning; a failed step contributes zero motion (SPEC §8).
  T_world_cam_ = core::compose(T_world_cam_, vro.T_prev_cur);
  StepResult step =
      step_from_vro(frame.timestamp, vro, vro_.current_features(), records_features());
  step.T_world_cam = T_world_cam_;
  return step;
}

}  // namespace ekfslam::pipeline
