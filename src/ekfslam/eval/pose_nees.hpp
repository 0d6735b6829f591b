#pragma once
// NEES of a pose estimate against the truth (SPEC §9), in the 6 minimal coordinates: the
// position error and the rotation-vector error, with the 7×7 covariance over [r, q] mapped
// to them. For a consistent estimator it is χ²(6); averaged over N Monte-Carlo runs, N·ANEES
// is χ²(6N).

#include <utility>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::eval {

/// eᵀ Σ⁻¹ e with e = core::minimal_pose_error(estimate, truth) and Σ =
/// core::minimal_pose_covariance(estimate.q, P_pose); +∞ when Σ is not positive definite.
double pose_nees(const core::Pose& estimate, const Mat7& P_pose, const core::Pose& truth);

/// Two-sided bounds [χ²_{dof·N}(α/2)/N, χ²_{dof·N}(1 − α/2)/N] of the average of N
/// independent χ²(dof) draws (the 95 % bounds of an ANEES for α = 0.05).
std::pair<double, double> average_chi_square_bounds(double dof, double count, double alpha = 0.05);

}  // namespace ekfslam::eval
