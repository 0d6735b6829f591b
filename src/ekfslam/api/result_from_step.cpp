#include "ekfslam/api/result_from_step.hpp"

#include <stdexcept>

#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::api {

Eigen::Isometry3d to_isometry(const core::Pose& T) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = T.rotation();
  iso.translation() = T.t;
  return iso;
}

core::Pose from_isometry(const Eigen::Isometry3d& T) {
  return core::Pose{T.translation(), core::quat_from_rotation_matrix(T.linear())};
}

ResetReason parse_reset_reason(const std::string& reason) {
  for (const ResetReason r :
       {ResetReason::none, ResetReason::consistency, ResetReason::vro_failure,
        ResetReason::odometry, ResetReason::covariance, ResetReason::non_finite}) {
    if (reason == to_string(r) || (reason.empty() && r == ResetReason::none)) {
      return r;
    }
  }
  throw std::logic_error("unknown reset reason '" + reason + "'");
}

Result result_from_step(const pipeline::StepResult& step) {
  if (!step.pose_covariance) {
    throw std::logic_error("the estimator reported no pose covariance");
  }
  Result result;
  result.timestamp = step.timestamp;
  result.T_world_cam = to_isometry(step.T_world_cam);
  result.covariance = core::minimal_pose_covariance(step.T_world_cam.q, *step.pose_covariance);
  result.odometry_failed = step.odometry_failed();
  result.repeated_frame = step.repeated_frame();
  result.odometry_status = step.vro_status;
  result.keypoints = step.keypoints;
  result.matches = step.matches;
  result.inliers = step.inliers;
  result.ms_per_stage = step.ms_per_stage;
  if (step.filter) {
    const pipeline::FilterDiagnostics& f = *step.filter;
    result.map_size = f.map_size;
    result.consistency = {f.tested, f.stable_features, f.pass_ratio, f.reset,
                          parse_reset_reason(f.reset_reason)};
  }
  return result;
}

}  // namespace ekfslam::api

namespace ekfslam {

const char* to_string(ResetReason reason) {
  switch (reason) {
    case ResetReason::none:
      return "none";
    case ResetReason::consistency:
      return "consistency";
    case ResetReason::vro_failure:
      return "vro_failure";
    case ResetReason::covariance:
      return "covariance";
    case ResetReason::odometry:
      return "odometry";
    case ResetReason::non_finite:
      return "non_finite";
  }
  return "?";
}

}  // namespace ekfslam
