#include "ekfslam/filter/consistency_monitor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ekfslam/core/binomial.hpp"
#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"

namespace ekfslam::filter {
namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  require_config(ok, std::string("ConsistencyConfig.") + field, rule, value);
}

bool is_probability(double p) {
  return p > 0.0 && p < 1.0;  // false for NaN
}

}  // namespace

const char* to_string(ConsistencyBounds bounds) {
  switch (bounds) {
    case ConsistencyBounds::paper:
      return "paper";
    case ConsistencyBounds::exact:
      return "exact";
  }
  return "unknown";
}

const char* to_string(NisVerdict verdict) {
  switch (verdict) {
    case NisVerdict::pass:
      return "pass";
    case NisVerdict::left_failure:
      return "left_failure";
    case NisVerdict::right_failure:
      return "right_failure";
  }
  return "unknown";
}

void validate(const ConsistencyConfig& c) {
  require(c.min_tracked_steps >= 1, "min_tracked_steps", ">= 1",
          static_cast<double>(c.min_tracked_steps));
  require(c.pass_ratio >= 0.0 && c.pass_ratio < 1.0, "pass_ratio", "in [0, 1)", c.pass_ratio);
  require(c.bounds == ConsistencyBounds::paper || c.bounds == ConsistencyBounds::exact, "bounds",
          "paper or exact", static_cast<double>(static_cast<int>(c.bounds)));
  require(is_probability(c.lower_probability), "lower_probability", "in (0, 1)",
          c.lower_probability);
  require(is_probability(c.upper_probability), "upper_probability", "in (0, 1)",
          c.upper_probability);
  require(c.failure_significance >= 0.0 && c.failure_significance < 1.0, "failure_significance",
          "in [0, 1)", c.failure_significance);
  require(c.upper_probability > c.lower_probability, "upper_probability", "> lower_probability",
          c.upper_probability);
}

NisBounds nis_bounds(const ConsistencyConfig& config, int steps_tracked) {
  if (steps_tracked < 1) {
    throw std::invalid_argument("nis_bounds: steps_tracked must be >= 1, got " +
                                std::to_string(steps_tracked));
  }
  if (config.bounds == ConsistencyBounds::paper) {
    return {core::chi_square_quantile(config.lower_probability, 2.0),
            core::chi_square_quantile(config.upper_probability, 2.0)};
  }
  const double p = static_cast<double>(steps_tracked);
  return {core::chi_square_quantile(config.lower_probability, 2.0 * p) / p,
          core::chi_square_quantile(config.upper_probability, 2.0 * p) / p};
}

ConsistencyMonitor::ConsistencyMonitor(const ConsistencyConfig& config) : config_(config) {
  validate(config_);
  if (config_.bounds == ConsistencyBounds::paper) {
    cache_.assign(1, nis_bounds(config_, config_.min_tracked_steps));
    return;
  }
  cache_.reserve(kCachedSteps);
  for (int k = 0; k < kCachedSteps; ++k) {
    cache_.push_back(nis_bounds(config_, config_.min_tracked_steps + k));
  }
}

NisBounds ConsistencyMonitor::bounds(int steps_tracked) const {
  if (config_.bounds == ConsistencyBounds::paper && steps_tracked >= 1) {
    return cache_.front();  // the same for every p
  }
  const int k = steps_tracked - config_.min_tracked_steps;
  if (k >= 0 && k < static_cast<int>(cache_.size())) {
    return cache_[static_cast<std::size_t>(k)];
  }
  return nis_bounds(config_, steps_tracked);
}

void ConsistencyMonitor::add(const FeatureInfo& feature, ConsistencyResult& result) const {
  if (feature.steps_tracked < config_.min_tracked_steps) {
    return;  // not stable
  }
  StableFeatureNis tested;
  tested.id = feature.id;
  tested.steps_tracked = feature.steps_tracked;
  tested.mean_nis = feature.mean_nis();
  tested.bounds = bounds(feature.steps_tracked);
  if (tested.mean_nis > tested.bounds.lower && tested.mean_nis < tested.bounds.upper) {
    tested.verdict = NisVerdict::pass;
    ++result.passed;
  } else if (tested.mean_nis <= tested.bounds.lower) {
    tested.verdict = NisVerdict::left_failure;
    ++result.left_failures;
  } else {
    tested.verdict = NisVerdict::right_failure;  // ≥ r2, or NaN: never a pass
    ++result.right_failures;
  }
  ++result.stable;
  result.features.push_back(tested);
}

void ConsistencyMonitor::finish(ConsistencyResult& result) const {
  result.tested = result.stable > 0;
  if (!result.tested) {
    result.pass_ratio = 1.0;
    result.failure_p_value = 1.0;
    result.consistent = true;
    return;
  }
  result.pass_ratio = static_cast<double>(result.passed) / static_cast<double>(result.stable);
  const double p_fail = config_.lower_probability + (1.0 - config_.upper_probability);
  result.failure_p_value =
      core::binomial_upper_tail(result.stable - result.passed, result.stable, p_fail);
  result.consistent =
      result.pass_ratio > config_.pass_ratio ||
      (config_.failure_significance > 0.0 && result.failure_p_value > config_.failure_significance);
}

ConsistencyResult ConsistencyMonitor::test(std::span<const FeatureInfo> inliers) const {
  ConsistencyResult result;
  result.features.reserve(inliers.size());
  for (const FeatureInfo& feature : inliers) {
    add(feature, result);
  }
  finish(result);
  return result;
}

ConsistencyResult ConsistencyMonitor::test(const EkfState& state,
                                           std::span<const std::size_t> inlier_indices) const {
  ConsistencyResult result;
  result.features.reserve(inlier_indices.size());
  for (const std::size_t i : inlier_indices) {
    if (i >= state.feature_count()) {
      throw std::out_of_range("ConsistencyMonitor::test: feature index " + std::to_string(i) +
                              " >= " + std::to_string(state.feature_count()));
    }
    add(state.features[i], result);
  }
  finish(result);
  return result;
}

}  // namespace ekfslam::filter
