#pragma once
// The range noise measured online from VRO's own matches (beyond the paper; docs/method.md,
// "Noise that matches the sensor": the range half of the first candidate).
//
// A new landmark's covariance is its keypoint's point noise (camera/point_noise.hpp): pixel σ
// across the ray, σ_range = base + ratio · range along it, both configured. What a sensor's
// range achieves depends on it and the scene (a ToF camera's phase noise falls with the
// amplitude; an RGB-D camera's depth with z², plus its colour/depth misregistration). Each ok
// VRO step gives, for every descriptor match (a in frame k−1, b in frame k), the difference of
// the ray lengths under the fitted motion
//   d = |p_b| − |T_prev_cur⁻¹ · p_a|,
// whose variance under the model is ûᵀ (Σ_b + R Σ_a Rᵀ) û along b's ray û = p_b / |p_b|
// (R: the rotation of T_prev_cur⁻¹; the pixel noise lies across the ray and hardly moves |p|).
// If the sensor's ray noise is `scale` times the model's, d² / that variance is scale² · χ²₁;
// scale² is estimated robustly over the last `window` of them (residual_window.hpp). All
// descriptor matches are used, for the reason keypoint_noise.hpp gives. The estimate depends on
// the frames only, never on the filter's map.

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/frontend/residual_window.hpp"

namespace ekfslam::frontend {

struct RangeNoiseConfig {
  bool enabled = false;             ///< false: the configured point noise (the paper)
  std::size_t window = 2000;        ///< residuals the median is taken over
  std::size_t min_residuals = 200;  ///< before this many, the scale is 1
  double min_scale = 0.1;
  double max_scale = 10.0;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const RangeNoiseConfig& config);

/// d² / (its variance under the keypoints' point noise) of every match in `matches`
/// (previous ↔ current) under the motion T_prev_cur (the pose of camera k in camera k−1), in
/// the order of `matches`; pairs with a point at the origin or a non-positive variance are
/// skipped. Throws std::invalid_argument for an index out of range.
std::vector<double> ray_residuals_sq(const FrameFeatures& previous, const FrameFeatures& current,
                                     std::span<const Match> matches, const core::Pose& T_prev_cur);

/// A camera point's covariance with the noise along its ray scaled by `scale`: A Σ Aᵀ,
/// A = I + (scale − 1) û ûᵀ, û = p_cam / |p_cam| (positive semi-definite whenever Σ is).
/// Σ unchanged for p_cam at the origin.
Mat3 with_ray_noise_scaled(const Mat3& covariance, const Vec3& p_cam, double scale);

class RangeNoiseEstimator {
 public:
  /// Throws ConfigError on an invalid configuration.
  explicit RangeNoiseEstimator(const RangeNoiseConfig& config);

  /// One step's normalized squared residuals (ray_residuals_sq); non-finite ones are ignored.
  /// Nothing when disabled.
  void add(std::span<const double> residuals_sq);

  /// The ray noise's scale over the configured model, clamped to [min_scale, max_scale];
  /// 1 before min_residuals (and when disabled).
  double scale() const { return scale_; }
  /// Residuals in the window.
  std::size_t residuals() const { return window_.size(); }

 private:
  RangeNoiseConfig config_;
  double scale_ = 1.0;
  ResidualWindow window_;  ///< the last config_.window residuals, scale² · χ²₁ each
};

}  // namespace ekfslam::frontend
