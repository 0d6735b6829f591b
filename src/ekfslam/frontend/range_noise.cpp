#include "ekfslam/frontend/range_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::frontend {

void validate(const RangeNoiseConfig& c) {
  require_config(c.window >= 1, "ekf.range_sigma_window", ">= 1", static_cast<double>(c.window));
  require_config(c.min_residuals >= 1 && c.min_residuals <= c.window,
                 "ekf.range_sigma_min_residuals", "in [1, ekf.range_sigma_window]",
                 static_cast<double>(c.min_residuals));
  require_config(c.min_scale > 0.0, "ekf.range_sigma_min_scale", "> 0", c.min_scale);
  require_config(c.max_scale >= c.min_scale, "ekf.range_sigma_max_scale",
                 ">= ekf.range_sigma_min_scale", c.max_scale);
}

std::vector<double> ray_residuals_sq(const FrameFeatures& previous, const FrameFeatures& current,
                                     std::span<const Match> matches, const core::Pose& T_prev_cur) {
  const core::Pose T_cur_prev = core::inverse(T_prev_cur);
  const Mat3 R = core::rotation_matrix(T_cur_prev.q);
  std::vector<double> out;
  out.reserve(matches.size());
  for (const Match& m : matches) {
    if (m.previous >= previous.keypoints.size() || m.current >= current.keypoints.size()) {
      throw std::invalid_argument("ray_residuals_sq: match index out of range");
    }
    const Keypoint& a = previous.keypoints[m.previous];
    const Keypoint& b = current.keypoints[m.current];
    const double length = b.p_cam.norm();
    const double predicted = T_cur_prev.transform(a.p_cam).norm();
    if (!(length > 0.0) || !(predicted > 0.0)) {
      continue;
    }
    const Vec3 u = b.p_cam / length;
    const double variance =
        u.dot((b.p_cam_covariance + R * a.p_cam_covariance * R.transpose()) * u);
    if (variance > 0.0 && std::isfinite(variance)) {
      const double d = length - predicted;
      out.push_back(d * d / variance);
    }
  }
  return out;
}

Mat3 with_ray_noise_scaled(const Mat3& covariance, const Vec3& p_cam, double scale) {
  const double length = p_cam.norm();
  if (!(length > 0.0)) {
    return covariance;
  }
  const Vec3 u = p_cam / length;
  const Mat3 A = Mat3::Identity() + (scale - 1.0) * u * u.transpose();
  return A * covariance * A.transpose();
}

RangeNoiseEstimator::RangeNoiseEstimator(const RangeNoiseConfig& config)
    : config_(validated(config)), window_(config_.window, 1.0) {}

void RangeNoiseEstimator::add(std::span<const double> residuals_sq) {
  if (!config_.enabled) {
    return;
  }
  if (const auto v = window_.add_and_estimate(residuals_sq, config_.min_residuals)) {
    scale_ = std::clamp(std::sqrt(*v), config_.min_scale, config_.max_scale);
  }
}

}  // namespace ekfslam::frontend
