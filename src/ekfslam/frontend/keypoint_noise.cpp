#include "ekfslam/frontend/keypoint_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ekfslam/core/error.hpp"

namespace ekfslam::frontend {
namespace {

/// The robust v (per-axis variance of r) of `residuals_sq` (keypoint_noise.hpp); `scratch`
/// is reused across calls.
double residual_variance(const std::vector<double>& residuals_sq, std::vector<double>& scratch) {
  if (residuals_sq.empty()) {
    return 0.0;
  }
  scratch = residuals_sq;
  const auto middle = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), middle, scratch.end());
  double v = *middle / (2.0 * std::numbers::ln2);  // the median of χ²₂ is 2 ln 2
  // E[χ²₂ | χ²₂ < g] for the 99 % quantile g = −2 ln 0.01.
  const double g = -2.0 * std::log(0.01);
  const double truncated_mean = (2.0 - (g + 2.0) * 0.01) / 0.99;
  for (int iteration = 0; iteration < 30 && v > 0.0; ++iteration) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const double r : residuals_sq) {
      if (r < g * v) {
        sum += r;
        ++n;
      }
    }
    const double next = n > 0 ? sum / static_cast<double>(n) / truncated_mean : v;
    const bool settled = std::abs(next - v) <= 1e-6 * v;
    v = next;
    if (settled) {
      break;
    }
  }
  return v;
}

}  // namespace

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
    : config_(config), sigma_px_(initial_sigma_px) {
  validate(config_);
  require_config(initial_sigma_px > 0.0, "ekf.pixel_sigma_px", "> 0", initial_sigma_px);
  window_.reserve(config_.window);
}

void KeypointNoiseEstimator::add(std::span<const double> residuals_sq) {
  if (!config_.enabled) {
    return;
  }
  for (const double r : residuals_sq) {
    if (!std::isfinite(r)) {
      continue;
    }
    if (window_.size() < config_.window) {
      window_.push_back(r);
    } else {
      window_[next_] = r;
      next_ = (next_ + 1) % config_.window;
    }
  }
  if (window_.size() < config_.min_residuals) {
    return;
  }
  const double v = residual_variance(window_, scratch_);
  sigma_px_ = std::clamp(std::sqrt(0.5 * v), config_.min_sigma_px, config_.max_sigma_px);
}

}  // namespace ekfslam::frontend
