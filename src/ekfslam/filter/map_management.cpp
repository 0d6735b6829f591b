#include "ekfslam/filter/map_management.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "ekfslam/core/error.hpp"

namespace ekfslam::filter {
namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  require_config(ok, std::string("MapManagementConfig.") + field, rule, value);
}

void require_image_size(int width, int height, const char* where) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument(std::string(where) + ": image size must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
}

struct Candidate {
  std::size_t index = 0;
  double weight = 0.0;
};

}  // namespace

void validate(const MapManagementConfig& c) {
  require(c.min_observed_ratio >= 0.0 && c.min_observed_ratio <= 1.0, "min_observed_ratio",
          "in [0, 1]", c.min_observed_ratio);
  require(c.min_predictions_to_judge >= 1, "min_predictions_to_judge", ">= 1",
          static_cast<double>(c.min_predictions_to_judge));
  require(c.max_steps_out_of_view >= 1, "max_steps_out_of_view", ">= 1",
          static_cast<double>(c.max_steps_out_of_view));
  require(c.target_features >= 1, "target_features", ">= 1",
          static_cast<double>(c.target_features));
}

bool is_obsolete(const FeatureInfo& feature, const MapManagementConfig& config) {
  return (feature.times_predicted_visible >= config.min_predictions_to_judge &&
          feature.observed_ratio() < config.min_observed_ratio) ||
         feature.steps_out_of_view >= config.max_steps_out_of_view;
}

std::vector<std::size_t> obsolete_features(std::span<const FeatureInfo> features,
                                           const MapManagementConfig& config) {
  std::vector<std::size_t> obsolete;
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (is_obsolete(features[i], config)) {
      obsolete.push_back(i);
    }
  }
  return obsolete;
}

std::vector<std::size_t> obsolete_features(const EkfState& state,
                                           const MapManagementConfig& config) {
  return obsolete_features(std::span<const FeatureInfo>(state.features), config);
}

std::size_t features_wanted(std::size_t tracked, const MapManagementConfig& config) {
  return tracked < config.target_features ? config.target_features - tracked : 0;
}

double centre_kernel_sigma(int width, int height) {
  require_image_size(width, height, "centre_kernel_sigma");
  const double w = width;
  const double h = height;
  return std::sqrt(w * w + h * h) / 4.0;
}

double centre_weight(const Vec2& pixel, int width, int height) {
  const double sigma = centre_kernel_sigma(width, height);
  const Vec2 centre(0.5 * (width - 1), 0.5 * (height - 1));
  const double d2 = (pixel - centre).squaredNorm();
  return std::exp(-d2 / (2.0 * sigma * sigma));
}

std::vector<std::size_t> select_new_features(std::span<const Vec2> candidates, int width,
                                             int height, std::size_t wanted,
                                             core::RandomSource& rng) {
  require_image_size(width, height, "select_new_features");
  std::vector<std::size_t> chosen;
  if (wanted == 0 || candidates.empty()) {
    return chosen;
  }
  // The wheel: the candidates not drawn yet, with their weights.
  std::vector<Candidate> wheel;
  wheel.reserve(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].allFinite()) {
      throw std::invalid_argument("select_new_features: candidate " + std::to_string(i) +
                                  " is not a finite pixel");
    }
    wheel.push_back({i, centre_weight(candidates[i], width, height)});
  }
  const std::size_t count = std::min(wanted, candidates.size());
  chosen.reserve(count);
  while (chosen.size() < count) {
    double total = 0.0;
    for (const Candidate& c : wheel) {
      total += c.weight;
    }
    const double u = rng.uniform();
    std::size_t pick = wheel.size() - 1;
    if (total > 0.0) {
      const double target = u * total;
      double cumulative = 0.0;
      for (std::size_t k = 0; k < wheel.size(); ++k) {
        if (wheel[k].weight <= 0.0) {
          continue;
        }
        pick = k;  // the last positive one if rounding leaves target ≥ the final sum
        cumulative += wheel[k].weight;
        if (target < cumulative) {
          break;
        }
      }
    } else {
      // Every remaining weight underflowed: draw uniformly.
      pick = std::min(static_cast<std::size_t>(u * static_cast<double>(wheel.size())),
                      wheel.size() - 1);
    }
    chosen.push_back(wheel[pick].index);
    wheel[pick] = wheel.back();  // remove without replacement
    wheel.pop_back();
  }
  return chosen;
}

}  // namespace ekfslam::filter
