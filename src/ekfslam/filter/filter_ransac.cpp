#include "ekfslam/filter/filter_ransac.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/filter/observation_model.hpp"

namespace ekfslam::filter {
namespace {

constexpr std::size_t kSampleSize = 3;

void check_config(const FilterRansacConfig& config) {
  if (!(config.confidence > 0.0 && config.confidence < 1.0)) {
    throw std::invalid_argument("FilterRansacConfig: confidence must be in (0, 1), got " +
                                std::to_string(config.confidence));
  }
  if (!(config.inlier_threshold_px > 0.0)) {
    throw std::invalid_argument("FilterRansacConfig: inlier_threshold_px must be > 0, got " +
                                std::to_string(config.inlier_threshold_px));
  }
}

void check_features(const EkfState& state, std::span<const IndividuallyCompatibleMatch> matches) {
  for (const IndividuallyCompatibleMatch& match : matches) {
    if (match.feature >= state.feature_count()) {
      throw std::invalid_argument("find_low_innovation_inliers: feature index " +
                                  std::to_string(match.feature) + " out of range (" +
                                  std::to_string(state.feature_count()) + " features)");
    }
  }
}

/// n_hyp = log(1 − μ) / log(1 − ε³), at least 1 (the hypothesis just drawn), at most `cap`.
std::size_t required_hypotheses(double inlier_ratio, double confidence, std::size_t cap) {
  const double all_inliers = inlier_ratio * inlier_ratio * inlier_ratio;
  if (all_inliers >= 1.0) {
    return std::min<std::size_t>(1, cap);
  }
  if (all_inliers <= 0.0) {
    return cap;
  }
  const double n = std::ceil(std::log(1.0 - confidence) / std::log(1.0 - all_inliers));
  if (!(n < static_cast<double>(cap))) {
    return cap;
  }
  return std::max<std::size_t>(1, static_cast<std::size_t>(n));
}

/// Three distinct indices in [0, n), n ≥ 3, uniformly.
std::array<std::size_t, kSampleSize> draw_sample(std::size_t n, core::RandomSource& rng) {
  const std::size_t a = rng.uniform_index(n);
  std::size_t b = rng.uniform_index(n - 1);
  if (b >= a) {
    ++b;
  }
  std::size_t c = rng.uniform_index(n - 2);
  const auto [lo, hi] = std::minmax(a, b);
  if (c >= lo) {
    ++c;
  }
  if (c >= hi) {
    ++c;
  }
  return {a, b, c};
}

/// The ICMs with |z − h(x̂)| < τ under the hypothesis x̂, into `support`; returns Σ|z − h|².
double evaluate_support(const VecX& x_hat, std::span<const IndividuallyCompatibleMatch> matches,
                        const camera::PinholeCamera& camera, double threshold_px,
                        std::vector<std::size_t>& support) {
  support.clear();
  const core::Pose T_world_cam = pose_of(x_hat);
  const double threshold_sq = threshold_px * threshold_px;
  double sum_sq = 0.0;
  for (std::size_t j = 0; j < matches.size(); ++j) {
    const std::optional<Vec2> h =
        observe_feature(camera, T_world_cam, feature_of(x_hat, matches[j].feature));
    if (!h) {
      continue;
    }
    const double e_sq = (matches[j].pixel - *h).squaredNorm();
    if (e_sq < threshold_sq) {
      support.push_back(j);
      sum_sq += e_sq;
    }
  }
  return sum_sq;
}

}  // namespace

FilterRansacResult find_low_innovation_inliers(const EkfState& state,
                                               std::span<const IndividuallyCompatibleMatch> matches,
                                               const camera::PinholeCamera& camera,
                                               const FilterRansacConfig& config,
                                               const UpdateConfig& update_config,
                                               core::RandomSource& rng) {
  check_config(config);
  check_features(state, matches);
  FilterRansacResult result;
  const std::size_t n = matches.size();
  if (n < kSampleSize) {
    return result;  // no RANSAC: every ICM goes to the high-innovation test
  }

  // Buffers reused across hypotheses.
  VecX x_hat(state.dimension());
  std::vector<std::size_t> support;
  support.reserve(n);
  std::vector<std::size_t>& best = result.low_innovation_inliers;
  best.reserve(n);
  double best_sum_sq = 0.0;
  std::array<Observation, kSampleSize> sample;

  std::size_t n_hyp = config.max_hypotheses;
  while (result.hypotheses < n_hyp) {
    ++result.hypotheses;
    const std::array<std::size_t, kSampleSize> drawn = draw_sample(n, rng);
    for (std::size_t s = 0; s < kSampleSize; ++s) {
      sample[s] = Observation{matches[drawn[s]].feature, matches[drawn[s]].pixel};
    }
    if (!mean_update(state, sample, camera, update_config, x_hat).ok()) {
      ++result.failed_hypotheses;
      continue;
    }
    const double sum_sq =
        evaluate_support(x_hat, matches, camera, config.inlier_threshold_px, support);
    const bool improves =
        support.size() > best.size() || (support.size() == best.size() && sum_sq < best_sum_sq);
    if (!improves) {
      continue;
    }
    best.swap(support);
    best_sum_sq = sum_sq;
    n_hyp = required_hypotheses(static_cast<double>(best.size()) / static_cast<double>(n),
                                config.confidence, config.max_hypotheses);
  }
  return result;
}

std::vector<std::size_t> find_high_innovation_inliers(
    const EkfState& updated_state, std::span<const IndividuallyCompatibleMatch> matches,
    std::span<const std::size_t> low_innovation_inliers, const camera::PinholeCamera& camera,
    const FilterRansacConfig& config, const UpdateConfig& update_config) {
  const double gate = core::chi_square_quantile(config.hii_gate_probability, 2.0);
  std::vector<bool> is_lii(matches.size(), false);
  for (const std::size_t j : low_innovation_inliers) {
    if (j >= matches.size()) {
      throw std::invalid_argument("find_high_innovation_inliers: LII index " + std::to_string(j) +
                                  " out of range (" + std::to_string(matches.size()) + " ICMs)");
    }
    is_lii[j] = true;
  }
  std::vector<std::size_t> hii;
  hii.reserve(matches.size());
  for (std::size_t j = 0; j < matches.size(); ++j) {
    if (is_lii[j]) {
      continue;
    }
    const std::optional<PredictedObservation> prediction =
        predict_observation(updated_state, matches[j].feature, camera, update_config);
    if (!prediction) {
      continue;
    }
    const Vec2 innovation = matches[j].pixel - prediction->pixel;
    if (normalized_innovation_squared(innovation, prediction->S) < gate) {
      hii.push_back(j);
    }
  }
  return hii;
}

void to_observations(std::span<const IndividuallyCompatibleMatch> matches,
                     std::span<const std::size_t> indices, std::vector<Observation>& out) {
  out.clear();
  out.reserve(indices.size());
  for (const std::size_t j : indices) {
    if (j >= matches.size()) {
      throw std::invalid_argument("to_observations: index " + std::to_string(j) +
                                  " out of range (" + std::to_string(matches.size()) + " ICMs)");
    }
    out.push_back(Observation{matches[j].feature, matches[j].pixel});
  }
}

}  // namespace ekfslam::filter
