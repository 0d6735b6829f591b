#pragma once
// 3-point RANSAC over 3-D correspondences for a rigid transform (SPEC §2.4), and the
// bootstrap covariance of the result (SPEC §2.6). Eigen only.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::frontend {

struct RansacConfig {
  double inlier_base_m = 0.03;        ///< inlier threshold: base + ratio · depth
  double inlier_depth_ratio = 0.01;   ///< (depth = z of the point in the destination frame)
  double confidence = 0.99;           ///< adaptive iteration count for this confidence
  std::size_t max_iterations = 1000;  ///< hard cap on hypotheses
  std::size_t min_inliers = 8;        ///< fewer inliers = failure
};

/// Why a RANSAC call did not produce a transform.
enum class RansacStatus { ok, too_few_correspondences, too_few_inliers, degenerate };

struct RansacResult {
  RansacStatus status = RansacStatus::too_few_correspondences;
  core::Pose T_dst_src;              ///< least-squares refit on all inliers (when ok)
  std::vector<std::size_t> inliers;  ///< indices into the correspondences
  std::size_t iterations = 0;        ///< hypotheses drawn
  double inlier_rms_m = 0.0;         ///< rms 3-D residual of the inliers after the refit
  bool ok() const { return status == RansacStatus::ok; }
};

/// Finds T_dst_src with dst ≈ T(src) robustly. src[i] ↔ dst[i]; throws
/// std::invalid_argument if the sizes differ (a caller bug, not a run-time outcome).
/// Inlier test: |dst − T(src)| < inlier_base_m + inlier_depth_ratio · max(0, dst.z).
/// On too_few_inliers, T_dst_src, inliers and inlier_rms_m are those of the best hypothesis
/// (for diagnostics).
RansacResult ransac_rigid_transform(std::span<const Vec3> src, std::span<const Vec3> dst,
                                    const RansacConfig& config, core::RandomSource& rng);

struct BootstrapConfig {
  std::size_t resamples = 100;        ///< SPEC §2.6
  double translation_floor_m = 1e-3;  ///< standard deviation added on the diagonal (Δr)
  double rotation_floor = 1e-4;       ///< standard deviation added on the diagonal (Δq)
};

/// 7×7 covariance over [Δr (3), Δq (4, w x y z)] of the rigid fit of the given inlier pairs:
/// resample the pairs with replacement, refit (core::fit_rigid_transform), take the sample
/// covariance around the mean, quaternions flipped into the hemisphere of `estimate.q`,
/// plus the diagonal floor (floor² added) so it is never singular. Degenerate resamples
/// are skipped; std::nullopt if fewer than half of them succeed (or fewer than 2, or fewer
/// than 3 pairs). Throws std::invalid_argument if the sizes of src and dst differ.
///
/// With per-point covariances (src_cov, dst_cov non-empty, one per pair), each resample is
/// fitted as `estimate` was: Horn, then refine_rigid_transform (anisotropic_fit.hpp).
std::optional<Mat7> bootstrap_covariance(std::span<const Vec3> src, std::span<const Vec3> dst,
                                         const core::Pose& estimate, const BootstrapConfig& config,
                                         core::RandomSource& rng,
                                         std::span<const Mat3> src_cov = {},
                                         std::span<const Mat3> dst_cov = {});

}  // namespace ekfslam::frontend
