#pragma once
// The filter consistency test (SPEC §5), the paper's contribution.
//
// A stable feature is an inlier of this step (LII or HII) tracked for p ≥ l steps in the
// current filter process. Its time-averaged NIS ε̄ = (1/p) Σ ε over those p steps (each ε from
// the prior prediction, FeatureInfo::mean_nis()) passes if r1 < ε̄ < r2. The filter is
// consistent when more than pass_ratio of the stable features pass; with no stable feature
// there is no test (and the filter counts as consistent). Beyond the paper
// (failure_significance > 0): also consistent when the failures are no more than a
// consistent filter would show, P(X ≥ failures) > failure_significance for X ~ Binomial(
// stable, lower_probability + 1 − upper_probability) — so that one odd feature among a few
// stable ones does not decide (docs/consistency.md, "How many failures are a failure").
//
// Bounds:
//   paper  [χ²₂(lower_probability), χ²₂(upper_probability)] = [0.1026, 5.9915] for every p
//          (the one-sample bounds of the paper).
//   exact  [χ²_{2p}(lower_probability) / p, χ²_{2p}(upper_probability) / p]: p·ε̄ of a
//          consistent filter is χ²(2p) (p = 5: [0.788, 3.661]; p = 10: [1.085, 3.141]).
//          Beyond the paper. Inliers already passed a 9.21 gate, so their NIS is truncated
//          and its mean is below 2.
// ε̄ ≤ r1 is a left failure (covariance overestimated), ε̄ ≥ r2 a right failure
// (covariance underestimated).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

enum class ConsistencyBounds { paper, exact };

/// "paper" or "exact".
const char* to_string(ConsistencyBounds bounds);

struct ConsistencyConfig {
  int min_tracked_steps = 5;  ///< l: stable once steps_tracked ≥ l
  double pass_ratio = 0.7;    ///< consistent iff passed / stable > pass_ratio
  ConsistencyBounds bounds = ConsistencyBounds::paper;
  double lower_probability = 0.05;  ///< r1 = the χ² quantile at this lower-tail probability
  double upper_probability = 0.95;  ///< r2 = the χ² quantile at this lower-tail probability
  /// 0: the paper's rule alone. > 0: failures with a binomial tail above this do not fail the
  /// filter (each stable feature of a consistent filter fails with probability
  /// lower_probability + 1 − upper_probability).
  double failure_significance = 0.0;
};

/// Throws ConfigError naming the field when a value is out of range:
/// min_tracked_steps ≥ 1, 0 ≤ pass_ratio < 1, 0 < lower_probability < upper_probability < 1,
/// 0 ≤ failure_significance < 1.
void validate(const ConsistencyConfig& config);

/// The acceptance interval (r1, r2) of ε̄.
struct NisBounds {
  double lower = 0.0;  ///< r1
  double upper = 0.0;  ///< r2
};

/// The bounds for a feature tracked for `steps_tracked` = p ≥ 1 steps (p only matters for
/// `exact`). Computes χ² quantiles each call (a few µs); ConsistencyMonitor caches them.
/// Throws std::invalid_argument if p < 1.
NisBounds nis_bounds(const ConsistencyConfig& config, int steps_tracked);

enum class NisVerdict {
  pass,           ///< r1 < ε̄ < r2
  left_failure,   ///< ε̄ ≤ r1: covariance overestimated
  right_failure,  ///< ε̄ ≥ r2: covariance underestimated
};

/// "pass", "left_failure" or "right_failure".
const char* to_string(NisVerdict verdict);

/// One stable feature as tested (for the run log).
struct StableFeatureNis {
  std::uint64_t id = 0;
  int steps_tracked = 0;  ///< p
  double mean_nis = 0.0;  ///< ε̄
  NisBounds bounds;
  NisVerdict verdict = NisVerdict::pass;
};

struct ConsistencyResult {
  bool tested = false;  ///< there was at least one stable feature
  std::size_t stable = 0;
  std::size_t passed = 0;
  std::size_t left_failures = 0;   ///< ε̄ ≤ r1
  std::size_t right_failures = 0;  ///< ε̄ ≥ r2
  double pass_ratio = 1.0;         ///< passed / stable; 1 when not tested
  /// P(X ≥ stable − passed) for X ~ Binomial(stable, lower_probability + 1 −
  /// upper_probability): how likely so many failures are for a consistent filter (1 when not
  /// tested).
  double failure_p_value = 1.0;
  /// pass_ratio > config.pass_ratio, or failure_p_value > config.failure_significance
  /// (when that is > 0), or not tested.
  bool consistent = true;
  std::vector<StableFeatureNis> features;  ///< every stable feature, in input order
};

/// The test of SPEC §5 with its bounds precomputed. Immutable after construction, so one
/// monitor may be shared by concurrent runs.
class ConsistencyMonitor {
 public:
  /// Validates the configuration (ConfigError) and precomputes the bounds of
  /// p = l … l + kCachedSteps − 1; longer tracks compute theirs on demand.
  explicit ConsistencyMonitor(const ConsistencyConfig& config = {});

  static constexpr int kCachedSteps = 128;

  const ConsistencyConfig& config() const { return config_; }

  /// nis_bounds(config(), p), from the cache when p is in it.
  NisBounds bounds(int steps_tracked) const;

  /// Tests the inliers of this step, each after its NIS of this step was recorded
  /// (FeatureInfo::record_inlier). Features tracked for fewer than l steps are skipped.
  ConsistencyResult test(std::span<const FeatureInfo> inliers) const;

  /// The same for the inliers given by their indices into state.features (each once).
  /// Throws std::out_of_range for an index ≥ state.feature_count().
  ConsistencyResult test(const EkfState& state, std::span<const std::size_t> inlier_indices) const;

 private:
  void add(const FeatureInfo& feature, ConsistencyResult& result) const;
  void finish(ConsistencyResult& result) const;

  ConsistencyConfig config_;
  std::vector<NisBounds> cache_;  ///< cache_[p − l]
};

}  // namespace ekfslam::filter
