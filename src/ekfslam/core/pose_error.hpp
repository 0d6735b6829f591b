#pragma once
// The error between two poses in 6 minimal coordinates, and the covariance of an estimate
// over [r, q] mapped to them: the coordinates of the pose NEES (eval/pose_nees.hpp) and of
// the pose covariances a run writes (io/pose_covariance_file.hpp).

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::core {

/// The pose error in minimal coordinates, e = [r − r̂; δθ] with q = q̂ ⊗ exp(δθ) (r, q the
/// truth, r̂, q̂ the estimate): the position error in the world frame, the rotation error in
/// the estimated camera frame.
Vec6 minimal_pose_error(const Pose& estimate, const Pose& truth);

/// The covariance of minimal_pose_error() from the 7×7 covariance over [r, q]: T P Tᵀ with
/// T = diag(I, 2 [L(q̂*)]_{1:3}), the Jacobian of δθ ≈ 2 vec(q̂* ⊗ q) at q = q̂.
Mat6 minimal_pose_covariance(const Quat& q_hat, const Mat7& P_pose);

}  // namespace ekfslam::core
