// The consistency test of SPEC §5: bounds (paper and exact), stable features, pass ratio,
// left/right failures, and the behaviour on χ²₂-distributed and mis-scaled NIS sequences.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/filter/consistency_monitor.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

/// A feature tracked for `steps` steps, each with NIS scale · χ²₂ (drawn as −2 ln U).
FeatureInfo chi2_feature(core::RandomSource& rng, int steps, double scale, std::uint64_t id = 0) {
  FeatureInfo f;
  f.id = id;
  for (int k = 0; k < steps; ++k) {
    f.record_predicted_visible();
    f.record_inlier(scale * -2.0 * std::log(1.0 - rng.uniform()));
  }
  return f;
}

/// A feature whose ε̄ is exactly `mean` (steps = 8, a power of two, keeps nis_sum / p exact).
FeatureInfo feature_with_mean(double mean, std::uint64_t id = 0) {
  FeatureInfo f;
  f.id = id;
  f.steps_tracked = 8;
  f.times_observed = 8;
  f.times_predicted_visible = 8;
  f.nis_sum = 8.0 * mean;
  return f;
}

/// Many features tracked 5 … 30 steps with NIS scale · χ²₂.
std::vector<FeatureInfo> chi2_features(std::uint64_t seed, double scale, int count = 200) {
  core::RandomSource rng(seed);
  std::vector<FeatureInfo> features;
  for (int i = 0; i < count; ++i) {
    const int steps = 5 + static_cast<int>(rng.uniform_index(26));
    features.push_back(chi2_feature(rng, steps, scale, static_cast<std::uint64_t>(i)));
  }
  return features;
}

ConsistencyConfig with_bounds(ConsistencyBounds bounds) {
  ConsistencyConfig c;
  c.bounds = bounds;
  return c;
}

TEST(ConsistencyMonitor, PaperBoundsAreTheTwoDofQuantilesForEveryP) {
  const ConsistencyMonitor monitor;  // defaults: paper
  for (const int p : {1, 5, 10, 200, 1000}) {
    const NisBounds b = monitor.bounds(p);
    EXPECT_NEAR(b.lower, 0.1026, 1e-4) << p;
    EXPECT_NEAR(b.upper, 5.9915, 1e-4) << p;
  }
}

TEST(ConsistencyMonitor, ExactBoundsEqualTheirFormula) {
  const ConsistencyConfig config = with_bounds(ConsistencyBounds::exact);
  const ConsistencyMonitor monitor(config);
  EXPECT_NEAR(monitor.bounds(5).lower, 0.788, 1e-3);
  EXPECT_NEAR(monitor.bounds(5).upper, 3.661, 1e-3);
  EXPECT_NEAR(monitor.bounds(10).lower, 1.085, 1e-3);
  EXPECT_NEAR(monitor.bounds(10).upper, 3.141, 1e-3);
  // Cached and computed on demand alike: χ²_{2p}(0.05)/p, χ²_{2p}(0.95)/p.
  for (const int p : {5, 6, 17, 5 + ConsistencyMonitor::kCachedSteps - 1,
                      5 + ConsistencyMonitor::kCachedSteps, 500}) {
    const double dp = p;
    EXPECT_DOUBLE_EQ(monitor.bounds(p).lower, core::chi_square_quantile(0.05, 2.0 * dp) / dp);
    EXPECT_DOUBLE_EQ(monitor.bounds(p).upper, core::chi_square_quantile(0.95, 2.0 * dp) / dp);
    EXPECT_DOUBLE_EQ(nis_bounds(config, p).upper, monitor.bounds(p).upper);
  }
  // The interval narrows around 2 as p grows.
  EXPECT_LT(monitor.bounds(100).upper - monitor.bounds(100).lower,
            monitor.bounds(10).upper - monitor.bounds(10).lower);
}

TEST(ConsistencyMonitor, ChiSquareNisPassesWithBothBounds) {
  for (const ConsistencyBounds bounds : {ConsistencyBounds::paper, ConsistencyBounds::exact}) {
    const ConsistencyMonitor monitor(with_bounds(bounds));
    const ConsistencyResult r = monitor.test(chi2_features(501, 1.0));
    EXPECT_TRUE(r.tested) << to_string(bounds);
    EXPECT_EQ(r.stable, 200u);
    EXPECT_GT(r.pass_ratio, 0.7) << to_string(bounds);
    EXPECT_TRUE(r.consistent) << to_string(bounds);
    if (bounds == ConsistencyBounds::exact) {
      // Each bound cuts 5 %: about 90 % pass (binomial σ ≈ 2 %).
      EXPECT_NEAR(r.pass_ratio, 0.9, 0.08);
    }
  }
}

TEST(ConsistencyMonitor, NisScaledByFourFailsOnTheRight) {
  for (const ConsistencyBounds bounds : {ConsistencyBounds::paper, ConsistencyBounds::exact}) {
    const ConsistencyMonitor monitor(with_bounds(bounds));
    const ConsistencyResult r = monitor.test(chi2_features(502, 4.0));
    EXPECT_TRUE(r.tested);
    EXPECT_LE(r.pass_ratio, 0.7) << to_string(bounds);
    EXPECT_FALSE(r.consistent) << to_string(bounds);
    EXPECT_EQ(r.left_failures + r.right_failures, r.stable - r.passed);
    EXPECT_GT(r.right_failures, 20 * r.left_failures) << "underestimated covariance";
  }
}

TEST(ConsistencyMonitor, NisScaledDownFailsOnTheLeft) {
  for (const ConsistencyBounds bounds : {ConsistencyBounds::paper, ConsistencyBounds::exact}) {
    const ConsistencyMonitor monitor(with_bounds(bounds));
    const ConsistencyResult r = monitor.test(chi2_features(503, 0.02));
    EXPECT_FALSE(r.consistent) << to_string(bounds);
    EXPECT_EQ(r.right_failures, 0u);
    EXPECT_GT(r.left_failures, 20 * r.passed + 1) << "overestimated covariance";
  }
}

TEST(ConsistencyMonitor, BoundsThemselvesFailOnTheirSide) {
  const ConsistencyMonitor monitor;
  const NisBounds b = monitor.bounds(8);
  const std::vector<FeatureInfo> features = {feature_with_mean(b.lower, 1),
                                             feature_with_mean(b.upper, 2),
                                             feature_with_mean(b.lower * 1.01, 3),
                                             feature_with_mean(b.upper * 0.99, 4),
                                             feature_with_mean(0.0, 5),
                                             feature_with_mean(50.0, 6)};
  const ConsistencyResult r = monitor.test(features);
  ASSERT_EQ(r.features.size(), 6u);
  const NisVerdict expected[] = {NisVerdict::left_failure, NisVerdict::right_failure,
                                 NisVerdict::pass,         NisVerdict::pass,
                                 NisVerdict::left_failure, NisVerdict::right_failure};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.features[i].id, i + 1);  // input order
    EXPECT_EQ(r.features[i].steps_tracked, 8);
    EXPECT_DOUBLE_EQ(r.features[i].mean_nis, features[i].mean_nis());
    EXPECT_EQ(r.features[i].verdict, expected[i]) << i;
  }
  EXPECT_EQ(r.passed, 2u);
  EXPECT_EQ(r.left_failures, 2u);
  EXPECT_EQ(r.right_failures, 2u);
}

TEST(ConsistencyMonitor, PassRatioMustExceedTheThreshold) {
  const ConsistencyMonitor monitor;
  auto run = [&](int passing) {
    std::vector<FeatureInfo> features;
    for (int i = 0; i < 10; ++i) {
      features.push_back(feature_with_mean(i < passing ? 2.0 : 9.0));
    }
    return monitor.test(features);
  };
  EXPECT_DOUBLE_EQ(run(7).pass_ratio, 0.7);
  EXPECT_FALSE(run(7).consistent);  // ≤ 0.7 resets
  EXPECT_TRUE(run(8).consistent);
}

TEST(ConsistencyMonitor, WithASignificanceFewFailuresAmongFewFeaturesDoNotFail) {
  // n stable features, f of them failing (ε̄ = 9 > 5.99), the rest at ε̄ = 2.
  const auto features = [](int n, int failing) {
    std::vector<FeatureInfo> out;
    for (int i = 0; i < n; ++i) {
      out.push_back(feature_with_mean(i < failing ? 9.0 : 2.0));
    }
    return out;
  };
  const ConsistencyMonitor paper;
  ConsistencyConfig c;
  c.failure_significance = 0.05;
  const ConsistencyMonitor binomial(c);
  // One of three: the paper's rule fails the filter (2/3 ≤ 0.7); P(X ≥ 1 | 3, 0.1) = 0.271.
  const ConsistencyResult one_of_three = binomial.test(features(3, 1));
  EXPECT_FALSE(paper.test(features(3, 1)).consistent);
  EXPECT_NEAR(one_of_three.failure_p_value, 0.271, 1e-12);
  EXPECT_TRUE(one_of_three.consistent);
  // Two of three: P = 0.028, significant.
  EXPECT_NEAR(binomial.test(features(3, 2)).failure_p_value, 0.028, 1e-12);
  EXPECT_FALSE(binomial.test(features(3, 2)).consistent);
  // One of one never fails the filter at 0.05 (P = 0.1).
  EXPECT_TRUE(binomial.test(features(1, 1)).consistent);
  EXPECT_FALSE(paper.test(features(1, 1)).consistent);
  // Ten: 3 failing are still within chance (P = 0.070), 4 are not (P = 0.013).
  EXPECT_FALSE(paper.test(features(10, 3)).consistent);
  EXPECT_TRUE(binomial.test(features(10, 3)).consistent);
  EXPECT_FALSE(binomial.test(features(10, 4)).consistent);
  // Many: the paper's rule decides (6 of 20 failing: P = 0.011; 15 of 50: P < 10⁻⁴).
  EXPECT_FALSE(binomial.test(features(20, 6)).consistent);
  EXPECT_FALSE(binomial.test(features(50, 15)).consistent);
  EXPECT_TRUE(binomial.test(features(50, 10)).consistent);  // the ratio passes: 0.8
  // The failure probability follows the configured levels: 0.2 + 0.1 per feature.
  c.lower_probability = 0.2;
  c.upper_probability = 0.9;
  EXPECT_NEAR(ConsistencyMonitor(c).test(features(2, 1)).failure_p_value, 1.0 - 0.7 * 0.7, 1e-12);
  // Not tested: p = 1.
  EXPECT_EQ(binomial.test(std::vector<FeatureInfo>{}).failure_p_value, 1.0);
}

TEST(ConsistencyMonitor, NoStableFeaturesMeansNoTest) {
  const ConsistencyMonitor monitor;
  for (const std::vector<FeatureInfo>& features :
       {std::vector<FeatureInfo>{}, std::vector<FeatureInfo>(3, FeatureInfo{})}) {
    const ConsistencyResult r = monitor.test(features);
    EXPECT_FALSE(r.tested);
    EXPECT_TRUE(r.consistent);
    EXPECT_EQ(r.stable, 0u);
    EXPECT_TRUE(r.features.empty());
  }
  // Tracked 4 < l = 5 steps with hopeless NIS: still no test.
  core::RandomSource rng(504);
  std::vector<FeatureInfo> young;
  for (int i = 0; i < 20; ++i) {
    young.push_back(chi2_feature(rng, 4, 100.0));
  }
  const ConsistencyResult r = monitor.test(young);
  EXPECT_FALSE(r.tested);
  EXPECT_TRUE(r.consistent);
}

TEST(ConsistencyMonitor, FeaturesTrackedFewerThanLStepsAreNotStable) {
  core::RandomSource rng(505);
  std::vector<FeatureInfo> features;
  for (int i = 0; i < 10; ++i) {
    features.push_back(chi2_feature(rng, 4, 100.0, 100 + i));  // young and bad: ignored
    features.push_back(feature_with_mean(2.0, i));             // p = 8, passes
  }
  const ConsistencyResult r = ConsistencyMonitor().test(features);
  EXPECT_EQ(r.stable, 10u);
  EXPECT_EQ(r.passed, 10u);
  EXPECT_TRUE(r.consistent);
  for (const StableFeatureNis& f : r.features) {
    EXPECT_LT(f.id, 100u);
  }
  // With l = 9 the p = 8 features are not stable either.
  ConsistencyConfig config;
  config.min_tracked_steps = 9;
  EXPECT_FALSE(ConsistencyMonitor(config).test(features).tested);
}

TEST(ConsistencyMonitor, IndicesIntoTheStateGiveTheSameResult) {
  core::RandomSource rng(506);
  EkfState state = test::random_state(rng, 6);
  for (std::size_t i = 0; i < 6; ++i) {
    const std::uint64_t id = state.features[i].id;
    state.features[i] = feature_with_mean(i % 2 == 0 ? 2.0 : 9.0, id);
  }
  const std::vector<std::size_t> inliers = {0, 1, 2, 4};
  const ConsistencyMonitor monitor;
  const ConsistencyResult r = monitor.test(state, inliers);
  EXPECT_EQ(r.stable, 4u);
  EXPECT_EQ(r.passed, 3u);
  EXPECT_EQ(r.right_failures, 1u);
  EXPECT_EQ(r.features[1].id, state.features[1].id);
  const std::vector<std::size_t> bad = {0, 6};
  EXPECT_THROW(monitor.test(state, bad), std::out_of_range);
}

TEST(ConsistencyMonitor, InvalidConfigurationNamesTheField) {
  auto expect_error = [](ConsistencyConfig c, const std::string& field) {
    try {
      ConsistencyMonitor monitor(c);
      ADD_FAILURE() << "no ConfigError for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ConsistencyConfig c;
  c.min_tracked_steps = 0;
  expect_error(c, "min_tracked_steps");
  c = {};
  c.pass_ratio = 1.0;
  expect_error(c, "pass_ratio");
  c = {};
  c.pass_ratio = std::nan("");
  expect_error(c, "pass_ratio");
  c = {};
  c.failure_significance = -0.1;
  expect_error(c, "failure_significance");
  c = {};
  c.failure_significance = 1.0;
  expect_error(c, "failure_significance");
  c = {};
  c.bounds = static_cast<ConsistencyBounds>(7);
  expect_error(c, "bounds");
  c = {};
  c.lower_probability = 0.0;
  expect_error(c, "lower_probability");
  c = {};
  c.upper_probability = 1.0;
  expect_error(c, "upper_probability");
  c = {};
  c.lower_probability = 0.95;
  c.upper_probability = 0.05;
  expect_error(c, "upper_probability");
  EXPECT_NO_THROW(validate(ConsistencyConfig{}));
  EXPECT_THROW(nis_bounds(ConsistencyConfig{}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::filter
