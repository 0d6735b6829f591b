#pragma once
// The covariance of the estimated pose in the world frame across filter processes.
//
// A filter process (SPEC §3, §5, §8) starts at an anchor pose that it treats as exact: a
// reset keeps x̂_{k−1|k−1} and re-initializes P with the VRO step variances only, so the
// process's own P covers the motion since its anchor and forgets the drift before it. The
// pose an estimator reports is T_world_cam = T_world_anchor ⊕ T_anchor_cam; to first order,
// with the anchor's error independent of the process's,
//   Σ_world = F Σ_anchor Fᵀ + P_process,   F = ∂(T_world_anchor ⊕ T_anchor_cam)/∂T_world_anchor,
// over the 7 parameters [r, q]. The first process's anchor is the given first pose (Σ = 0),
// so `ekf` reports its P unchanged.

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::pipeline {

class WorldPoseCovariance {
 public:
  /// A new process anchored at `T_world_anchor`, whose world covariance is
  /// `anchor_covariance` (7×7 over [r, q]).
  void anchor(const core::Pose& T_world_anchor, const Mat7& anchor_covariance);

  /// The world covariance of `T_world_cam`, estimated by the current process with pose
  /// covariance `P_process`.
  Mat7 of(const core::Pose& T_world_cam, const Mat7& P_process) const;

 private:
  core::Pose T_world_anchor_;
  Mat7 anchor_covariance_ = Mat7::Zero();
};

/// The dead-reckoning covariance after one more step (the VRO estimator's): F P Fᵀ + G Q Gᵀ
/// with F, G the motion model's Jacobians (filter/motion_model.hpp) at `T_world_prev` and
/// the step `T_prev_cur` with covariance `Q`.
Mat7 propagate_pose_covariance(const core::Pose& T_world_prev, const Mat7& P,
                               const core::Pose& T_prev_cur, const Mat7& Q);

}  // namespace ekfslam::pipeline
