#pragma once
// Rigid transform between two 3-D point sets whose points have anisotropic noise: a
// back-projected point is far less certain along its ray (range noise, cm) than across it
// (pixel noise, mm). Horn's isotropic least squares weighs both alike; this refines its
// result by Gauss–Newton on the Mahalanobis residuals
//
//   min_T  Σᵢ rᵢᵀ (Σ_dst,i + R Σ_src,i Rᵀ)⁻¹ rᵢ,   rᵢ = dstᵢ − (R srcᵢ + t),
//
// with the update T ← Exp(δ) T on SO(3) × R³ (δ = [ω; τ]).

#include <optional>
#include <span>

#include "ekfslam/core/pose.hpp"

namespace ekfslam::frontend {

struct AnisotropicFitConfig {
  int max_iterations = 10;
  double tolerance = 1e-10;  ///< stop when |δ| falls below this
};

/// Refines T_dst_src from `T_init` by Gauss–Newton; T_init itself when the refit ends at a
/// higher cost (so the cost never ends above T_init's). std::nullopt when the sizes differ, fewer
/// than 3 pairs are given, a covariance is not positive definite, or the normal equations at T_init
/// are singular.
std::optional<core::Pose> refine_rigid_transform(std::span<const Vec3> src,
                                                 std::span<const Vec3> dst,
                                                 std::span<const Mat3> src_cov,
                                                 std::span<const Mat3> dst_cov,
                                                 const core::Pose& T_init,
                                                 const AnisotropicFitConfig& config = {});

}  // namespace ekfslam::frontend
