#include "ekfslam/pipeline/world_pose_covariance.hpp"

#include "ekfslam/filter/motion_model.hpp"

namespace ekfslam::pipeline {

void WorldPoseCovariance::anchor(const core::Pose& T_world_anchor, const Mat7& anchor_covariance) {
  T_world_anchor_ = T_world_anchor;
  anchor_covariance_ = anchor_covariance;
}

Mat7 WorldPoseCovariance::of(const core::Pose& T_world_cam, const Mat7& P_process) const {
  if (anchor_covariance_.isZero(0.0)) {
    return P_process;
  }
  const core::Pose T_anchor_cam = core::compose(core::inverse(T_world_anchor_), T_world_cam);
  Mat7 F;
  filter::propagate_pose(T_world_anchor_, T_anchor_cam, &F, nullptr);
  const Mat7 P = F * anchor_covariance_ * F.transpose() + P_process;
  return 0.5 * (P + P.transpose());
}

Mat7 propagate_pose_covariance(const core::Pose& T_world_prev, const Mat7& P,
                               const core::Pose& T_prev_cur, const Mat7& Q) {
  Mat7 F, G;
  filter::propagate_pose(T_world_prev, T_prev_cur, &F, &G);
  const Mat7 P_next = F * P * F.transpose() + G * Q * G.transpose();
  return 0.5 * (P_next + P_next.transpose());  // no asymmetry accumulates over a long run
}

}  // namespace ekfslam::pipeline
