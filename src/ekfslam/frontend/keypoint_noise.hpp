#pragma once
// The keypoints' pixel noise σ measured online from VRO's own inliers (beyond the paper;
// docs/method.md, "Noise that matches the sensor").
//
// SPEC §4.B and §6 assume σ = 1 px for every keypoint: the EKF's R = σ² I and the lateral
// part of a new landmark's covariance. What a detector achieves depends on the sensor, the
// scene and the image size (SIFT on rendered images: a fraction of a pixel). Each ok VRO step
// gives, for every descriptor match (a in frame k−1, b in frame k), the reprojection residual
// under the fitted motion
//   r = b − π(T_prev_cur⁻¹ · p_a).
// A right match's two pixel noises make r ~ N(0, v I), v = 2σ² (the range noise of p_a moves
// the projection along the epipolar line by f·|t|·σ_range/z², a few hundredths of a pixel at
// 10 frames/s; it and the fit's own error make the estimate slightly conservative), so
// |r|²/v is χ²₂. Wrong matches are scattered far wider. Over a window of the last `window`
// residuals, v is estimated robustly (residual_window.hpp: from the median, χ²₂'s being 2 ln 2,
// refined by the mean below χ²₂(0.99)·v over that truncated χ²₂'s mean, 1.907); σ̂ = √(v/2). All
// descriptor matches are used, not only RANSAC's inliers: RANSAC's 3-D threshold (a few pixels on a
// small ToF image) would cut the tail of a large pixel noise and bias σ̂ low. The estimate depends
// on the frames only, never on the filter's map: the consistency test that uses it still judges the
// map. ekf and ekf-fr use σ̂ for R only; a new landmark's covariance keeps the configured point
// noise (measured both ways in docs/method.md).

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/frontend/residual_window.hpp"

namespace ekfslam::frontend {

struct KeypointNoiseConfig {
  bool enabled = true;              ///< false: σ stays the configured one (the paper)
  std::size_t window = 2000;        ///< residuals the median is taken over
  std::size_t min_residuals = 200;  ///< before this many, the configured σ holds
  double min_sigma_px = 0.05;
  double max_sigma_px = 10.0;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const KeypointNoiseConfig& config);

/// |r|² of every match in `matches` (previous ↔ current) under the motion T_prev_cur (the
/// pose of camera k in camera k−1), in the order of `matches`; pairs whose point does not
/// project into camera k are skipped. Throws std::invalid_argument for an index out of range.
std::vector<double> reprojection_residuals_sq(const FrameFeatures& previous,
                                              const FrameFeatures& current,
                                              std::span<const Match> matches,
                                              const core::Pose& T_prev_cur,
                                              const camera::PinholeCamera& camera);

class KeypointNoiseEstimator {
 public:
  /// `initial_sigma_px` holds until min_residuals are in. Throws ConfigError on an invalid
  /// configuration or a non-positive initial σ.
  KeypointNoiseEstimator(const KeypointNoiseConfig& config, double initial_sigma_px);

  /// One step's squared residuals; non-finite ones are ignored. Nothing when disabled.
  void add(std::span<const double> residuals_sq);

  /// σ̂ [px], clamped to [min_sigma_px, max_sigma_px]; the initial σ before min_residuals.
  double sigma_px() const { return sigma_px_; }
  /// Residuals in the window.
  std::size_t residuals() const { return window_.size(); }

 private:
  KeypointNoiseConfig config_;
  double sigma_px_;
  ResidualWindow window_;  ///< the last config_.window residuals, χ²₂ each
};

}  // namespace ekfslam::frontend
