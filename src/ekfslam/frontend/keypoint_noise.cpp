#include "ekfslam/frontend/keypoint_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ekfslam/core/error.hpp"

namespace ekfslam::frontend {
void validate(const KeypointNoiseConfig& c) {
  require_config(c.window >= 1, "ekf.pixel_sigma_window", ">= 1", static_cast<double>(c.window));
  require_config(c.min_residuals >= 1 && c.min_residuals <= c.window,
                 "ekf.pixel_sigma_min_residuals", "in [1, ekf.pixel_sigma_window]",
                 static_cast<double>(c.min_residuals));
  require_config(c.min_sigma_px > 0.0, "ekf.pixel_sigma_min_px", "> 0", c.min_sigma_px);
  require_config(c.max_sigma_px > c.min_sigma_px, "ekf.pixel_sigma_max_px",
                 "> ekf.pixel_sigma_min_px", c.max_sigma_px);
}

std::vector<double> reprojection_residuals_sq(const FrameFeatures& previous,
                                              const FrameFeatures& current,
                                              std::span<const Match> matches,
                                              const core::Pose& T_prev_cur,
                                              const camera::PinholeCamera& camera) {
  const core::Pose T_cur_prev = core::inverse(T_prev_cur);
  std::vector<double> out;
  out.reserve(matches.size());
  for (const Match& m : matches) {
    if (m.previous >= previous.keypoints.size() || m.current >= current.keypoints.size()) {
      throw std::invalid_argument("reprojection_residuals_sq: match index out of range");
    }
    const std::optional<Vec2> predicted =
        camera.project(T_cur_prev.transform(previous.keypoints[m.previous].p_cam));
    if (predicted) {
      out.push_back((current.keypoints[m.current].pixel - *predicted).squaredNorm());
    }
  }
  return out;
}

KeypointNoiseEstimator::KeypointNoiseEstimator(const KeypointNoiseConfig& config,
                                               double initial_sigma_px)
    : config_(validated(config)), sigma_px_(initial_sigma_px), window_(config_.window, 2.0) {
  require_config(initial_sigma_px > 0.0, "ekf.pixel_sigma_px", "> 0", initial_sigma_px);
}

void KeypointNoiseEstimator::add(std::span<const double> residuals_sq) {
  if (!config_.enabled) {
    return;
  }
  if (const auto v = window_.add_and_estimate(residuals_sq, config_.min_residuals)) {
    sigma_px_ = std::clamp(std::sqrt(0.5 * *v), config_.min_sigma_px, config_.max_sigma_px);
  }
}

}  // namespace ekfslam::frontend
