#pragma once
// The self-check of `ekf-fr` against its own odometry (beyond the paper, docs/method.md):
// the filter's pose must stay within the joint covariance of the VRO chain since the start
// of the current filter process.
//
// A process starts at an anchor pose with pose covariance P₀ (SPEC §3, §5). The chain
// composes every VRO step u_k with covariance Q_k from there, exactly as the filter's
// prediction does but without the map updates (F P Fᵀ + G Q Gᵀ, world_pose_covariance.hpp).
// At step k the filter's pose x̂ and the chain's pose c differ by e = minimal_pose_error(x̂, c)
// (core/pose_error.hpp) and
//   d² = eᵀ (Σ_c + Σ_x̂)⁻¹ e,
// both covariances mapped to the same minimal coordinates around x̂'s orientation. The sum
// is conservative: if the filter fused the chain with independent map information, the
// difference would have covariance Σ_c − Σ_x̂ ≤ Σ_c + Σ_x̂. The two agree while
// d² < χ²₆(probability); a larger d² means the map moved the pose further than its own
// measurements support (wrong matches, a corrupted map).

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::pipeline {

class OdometryChain {
 public:
  /// A new process: the chain restarts at `T_world_cam` with pose covariance `P_pose`.
  void restart(const core::Pose& T_world_cam, const Mat7& P_pose);
  /// One more VRO step (a failure too: zero motion with its large covariance).
  void advance(const core::Pose& T_prev_cur, const Mat7& Q);

  /// d² of the filter's pose `T_world_cam` (pose covariance `P_pose` in the same process)
  /// against the chain; +∞ when the joint covariance is not positive definite.
  [[nodiscard]] double squared_distance(const core::Pose& T_world_cam, const Mat7& P_pose) const;

  const core::Pose& pose() const { return T_world_cam_; }
  const Mat7& covariance() const { return P_; }

 private:
  core::Pose T_world_cam_;
  Mat7 P_ = Mat7::Zero();
};

}  // namespace ekfslam::pipeline
