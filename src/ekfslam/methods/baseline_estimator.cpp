#include "ekfslam/methods/baseline_estimator.hpp"

namespace ekfslam::methods {

BaselineEstimator::BaselineEstimator(baseline::RgbdOdometryKind kind,
                                     const baseline::BaselineConfig& config,
                                     const baseline::BaselineInput& input,
                                     const core::Pose& T_world_cam0)
    : odometry_(kind, config, input), T_world_cam_(T_world_cam0) {}

pipeline::StepResult BaselineEstimator::process(const io::Frame& frame) {
  const baseline::RgbdOdometryStep odometry = odometry_.process(frame);
  T_world_cam_ = core::compose(T_world_cam_, odometry.T_prev_cur);
  pipeline::StepResult step;
  step.timestamp = frame.timestamp;
  step.T_world_cam = T_world_cam_;
  step.vro_failed = odometry.status == baseline::RgbdOdometryStatus::failed;
  step.vro_status = baseline::to_string(odometry.status);
  step.ms_per_stage = {{"convert", odometry.convert_ms}, {"odometry", odometry.odometry_ms}};
  return step;
}

}  // namespace ekfslam::methods
