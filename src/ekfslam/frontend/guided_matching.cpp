#include "ekfslam/frontend/guided_matching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ekfslam/core/error.hpp"

namespace ekfslam::frontend {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

void validate(const GuidedMatchConfig& config) {
  if (!(std::isfinite(config.radius_px) && config.radius_px > 0.0)) {
    throw ConfigError("GuidedMatchConfig.radius_px = " + std::to_string(config.radius_px) +
                      ": must be > 0");
  }
  if (!(std::isfinite(config.ratio) && config.ratio > 0.0 && config.ratio <= 1.0)) {
    throw ConfigError("GuidedMatchConfig.ratio = " + std::to_string(config.ratio) +
                      ": must be in (0, 1]");
  }
}

void validate_inputs(std::span<const PixelPrediction> predictions, const Descriptors& previous,
                     std::span<const Keypoint> current_keypoints, const Descriptors& current) {
  if (current.size() != current_keypoints.size()) {
    throw std::invalid_argument("match_guided: " + std::to_string(current_keypoints.size()) +
                                " current keypoints but " + std::to_string(current.size()) +
                                " descriptors");
  }
  if (!previous.empty() && !current.empty() &&
      (previous.kind() != current.kind() || previous.dimension() != current.dimension())) {
    throw std::invalid_argument("match_guided: descriptor kinds or dimensions differ (" +
                                std::to_string(previous.dimension()) + " vs " +
                                std::to_string(current.dimension()) + ")");
  }
  for (const PixelPrediction& p : predictions) {
    if (p.previous >= previous.size()) {
      throw std::out_of_range("match_guided: prediction of reference keypoint " +
                              std::to_string(p.previous) + " of " +
                              std::to_string(previous.size()));
    }
  }
}

}  // namespace

std::vector<PixelPrediction> predict_pixels(std::span<const Keypoint> reference,
                                            const core::Pose& T_prev_cur,
                                            const camera::PinholeCamera& camera) {
  const core::Pose T_cur_prev = core::inverse(T_prev_cur);
  std::vector<PixelPrediction> predictions;
  predictions.reserve(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (const auto pixel = camera.project(T_cur_prev.transform(reference[i].p_cam))) {
      predictions.push_back({i, *pixel});
    }
  }
  return predictions;
}

double radius_from_diagonal(const camera::PinholeCamera& camera, double fraction) {
  return fraction *
         std::hypot(static_cast<double>(camera.width()), static_cast<double>(camera.height()));
}

std::vector<Match> match_guided(std::span<const PixelPrediction> predictions,
                                const Descriptors& previous,
                                std::span<const Keypoint> current_keypoints,
                                const Descriptors& current, const GuidedMatchConfig& config) {
  validate(config);
  validate_inputs(predictions, previous, current_keypoints, current);
  const double radius2 = config.radius_px * config.radius_px;

  // Per current keypoint, the accepted reference with the smallest descriptor distance.
  std::vector<Match> claim(current_keypoints.size(), Match{kNone, 0, kInf});
  for (const PixelPrediction& p : predictions) {
    double best = kInf;
    double second = kInf;
    std::size_t best_index = kNone;
    for (std::size_t j = 0; j < current_keypoints.size(); ++j) {
      if ((current_keypoints[j].pixel - p.pixel).squaredNorm() > radius2) {
        continue;
      }
      const double d = previous.distance(p.previous, current, j);
      if (d < best) {
        second = best;
        best = d;
        best_index = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_index == kNone || !(best < config.ratio * second)) {
      continue;
    }
    Match& c = claim[best_index];
    if (best < c.distance || (best == c.distance && p.previous < c.previous)) {
      c = {p.previous, best_index, best};
    }
  }

  std::vector<Match> matches;
  for (const Match& c : claim) {
    if (c.previous != kNone) {
      matches.push_back(c);
    }
  }
  return matches;
}

}  // namespace ekfslam::frontend
