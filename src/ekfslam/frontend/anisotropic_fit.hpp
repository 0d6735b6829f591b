#pragma once
// Rigid transform between two 3-D point sets whose points have anisotropic noise: a
// back-projected point is far less certain along its ray (range noise, cm) than across it
// (pixel noise, mm). Horn's isotropic least squares weighs both alike; this refines its
// result by Gauss–Newton on the Mahalanobis residuals
//
//   min_T  Σᵢ rᵢᵀ (Σ_dst,i + R Σ_src,i Rᵀ)⁻¹ rᵢ,   rᵢ = dstᵢ − (R srcᵢ + t),
//
// with the update T ← Exp(δ) T on SO(3) × R³ (δ = [ω; τ]), damped (Levenberg–Marquardt).

#include <optional>
#include <span>

#include "ekfslam/core/pose.hpp"

namespace ekfslam::frontend {

struct AnisotropicFitConfig {
  int max_iterations = 10;   ///< linearizations
  double tolerance = 1e-10;  ///< stop when |δ| falls below this
  /// Levenberg–Marquardt: H + λ diag(H); λ ×10 after a step that raises the cost (retried),
  /// ÷10 after one that lowers it; no step once λ exceeds max_damping.
  double initial_damping = 1e-6;
  double max_damping = 1e6;
};

/// Refines T_dst_src from `T_init` by Levenberg–Marquardt: the cost never ends above
/// T_init's. std::nullopt when the sizes differ, fewer than 3 pairs are given, a covariance
/// is not positive definite, or the normal equations at T_init are singular.
std::optional<core::Pose> refine_rigid_transform(std::span<const Vec3> src,
                                                 std::span<const Vec3> dst,
                                                 std::span<const Mat3> src_cov,
                                                 std::span<const Mat3> dst_cov,
                                                 const core::Pose& T_init,
                                                 const AnisotropicFitConfig& config = {});

}  // namespace ekfslam::frontend
