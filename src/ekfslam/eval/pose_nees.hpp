#pragma once
// NEES of a pose estimate against the truth (SPEC §9), in the 6 minimal coordinates: the
// position error and the rotation-vector error, with the 7×7 covariance over [r, q] mapped
// to them. For a consistent estimator it is χ²(6); averaged over N Monte-Carlo runs, N·ANEES
// is χ²(6N).

#include <utility>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::eval {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// The pose error in minimal coordinates, e = [r − r̂; δθ] with q = q̂ ⊗ exp(δθ) (r, q the
/// truth, r̂, q̂ the estimate).
Vec6 minimal_pose_error(const core::Pose& estimate, const core::Pose& truth);

/// The covariance of minimal_pose_error() from the 7×7 covariance over [r, q]: T P Tᵀ with
/// T = diag(I, 2 [L(q̂*)]_{1:3}), the Jacobian of δθ ≈ 2 vec(q̂* ⊗ q) at q = q̂.
Mat6 minimal_pose_covariance(const Quat& q_hat, const Mat7& P_pose);

/// eᵀ Σ⁻¹ e with e and Σ as above; +∞ when Σ is not positive definite.
double pose_nees(const core::Pose& estimate, const Mat7& P_pose, const core::Pose& truth);

/// Two-sided bounds [χ²_{dof·N}(α/2)/N, χ²_{dof·N}(1 − α/2)/N] of the average of N
/// independent χ²(dof) draws (the 95 % bounds of an ANEES for α = 0.05).
std::pair<double, double> average_chi_square_bounds(double dof, double count, double alpha = 0.05);

}  // namespace ekfslam::eval
