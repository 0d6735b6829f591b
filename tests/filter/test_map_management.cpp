// Map management (SPEC §6): obsolete features, how many new ones, and the centre-weighted
// roulette wheel that picks them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/filter/map_management.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

constexpr int kWidth = 176;  // SR4000
constexpr int kHeight = 144;

FeatureInfo counted(int predicted, int observed) {
  FeatureInfo f;
  f.times_predicted_visible = predicted;
  f.times_observed = observed;
  return f;
}

TEST(MapManagement, ObsoleteFeaturesAreJudgedOncePredictedThreeTimes) {
  const std::vector<FeatureInfo> features = {
      counted(3, 0),   // 0: predicted 3 times, never observed: removed
      counted(2, 0),   // 1: young (predicted < 3): kept
      counted(4, 2),   // 2: ratio exactly 0.5: kept
      counted(5, 2),   // 3: ratio 0.4: removed
      counted(0, 0),   // 4: never predicted: kept
      counted(10, 9),  // 5: well observed: kept
  };
  EXPECT_EQ(obsolete_features(features), (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(is_obsolete(features[0]));
  EXPECT_FALSE(is_obsolete(features[1]));
  EXPECT_FALSE(is_obsolete(features[2]));

  MapManagementConfig strict;
  strict.min_predictions_to_judge = 2;
  strict.min_observed_ratio = 0.6;
  EXPECT_EQ(obsolete_features(features, strict), (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(MapManagement, FeaturesThatLeftTheViewAreRemoved) {
  FeatureInfo feature;
  for (int i = 0; i < 10; ++i) {  // a well-tracked feature
    feature.record_predicted_visible();
    feature.record_inlier(1.0);
  }
  feature.record_out_of_view();
  feature.record_out_of_view();
  EXPECT_FALSE(is_obsolete(feature));  // 2 steps out of view: may come back
  feature.record_predicted_visible();  // it did: the count restarts
  feature.record_out_of_view();
  feature.record_out_of_view();
  EXPECT_FALSE(is_obsolete(feature));
  feature.record_out_of_view();
  EXPECT_TRUE(is_obsolete(feature));  // 3 in a row: left behind
  MapManagementConfig patient;
  patient.max_steps_out_of_view = 4;
  EXPECT_FALSE(is_obsolete(feature, patient));
}

TEST(MapManagement, ObsoleteFeaturesOfAState) {
  core::RandomSource rng(601);
  EkfState state = test::random_state(rng, 4);
  state.features[1].times_predicted_visible = 6;
  state.features[1].times_observed = 1;
  state.features[3].times_predicted_visible = 3;
  EXPECT_EQ(obsolete_features(state), (std::vector<std::size_t>{1, 3}));
}

TEST(MapManagement, FeaturesWantedFillsUpToTheTarget) {
  EXPECT_EQ(features_wanted(0), 50u);
  EXPECT_EQ(features_wanted(49), 1u);
  EXPECT_EQ(features_wanted(50), 0u);
  EXPECT_EQ(features_wanted(70), 0u);
  MapManagementConfig c;
  c.target_features = 10;
  EXPECT_EQ(features_wanted(4, c), 6u);
}

TEST(MapManagement, CentreKernelPutsTheCornersAtTwoSigma) {
  const double sigma = centre_kernel_sigma(kWidth, kHeight);
  EXPECT_DOUBLE_EQ(sigma, std::hypot(176.0, 144.0) / 4.0);
  EXPECT_DOUBLE_EQ(centre_weight(Vec2(87.5, 71.5), kWidth, kHeight), 1.0);
  for (const Vec2& corner :
       {Vec2(-0.5, -0.5), Vec2(175.5, -0.5), Vec2(-0.5, 143.5), Vec2(175.5, 143.5)}) {
    EXPECT_NEAR(centre_weight(corner, kWidth, kHeight), std::exp(-2.0), 1e-12);
  }
  EXPECT_NEAR(centre_weight(Vec2(87.5 + sigma, 71.5), kWidth, kHeight), std::exp(-0.5), 1e-12);
  EXPECT_THROW(centre_weight(Vec2(0, 0), 0, kHeight), std::invalid_argument);
}

TEST(MapManagement, SelectionFrequencyFollowsTheKernel) {
  // Two candidates, the centre and the corner pixel (0, 0); draw one, many times.
  const std::vector<Vec2> candidates = {Vec2(87.5, 71.5), Vec2(0.0, 0.0)};
  // w = exp(−d²/(2σ²)), written out independently of the implementation.
  const double sigma2 = (176.0 * 176.0 + 144.0 * 144.0) / 16.0;
  const double w_corner = std::exp(-(87.5 * 87.5 + 71.5 * 71.5) / (2.0 * sigma2));  // ≈ 0.139
  const double expected_ratio = 1.0 / w_corner;                                     // ≈ 7.2
  core::RandomSource rng(602);
  int counts[2] = {0, 0};
  constexpr int kDraws = 20000;
  for (int k = 0; k < kDraws; ++k) {
    const std::vector<std::size_t> chosen =
        select_new_features(candidates, kWidth, kHeight, 1, rng);
    ASSERT_EQ(chosen.size(), 1u);
    ++counts[chosen[0]];
  }
  ASSERT_GT(counts[1], 0);
  const double ratio = static_cast<double>(counts[0]) / counts[1];
  // The corner's count is binomial (p ≈ 0.122, σ ≈ 46 of ≈ 2430), so the ratio's relative
  // standard deviation is ≈ 2 %: a 10 % tolerance is ≈ 5σ. A uniform draw gives 1, a
  // kernel with σ twice as wide ≈ 1.6.
  EXPECT_NEAR(ratio / expected_ratio, 1.0, 0.10) << counts[0] << " : " << counts[1];
}

TEST(MapManagement, SelectionIsWithoutReplacement) {
  core::RandomSource rng(603);
  std::vector<Vec2> candidates;
  for (int i = 0; i < 30; ++i) {
    candidates.emplace_back(rng.uniform(-0.5, 175.5), rng.uniform(-0.5, 143.5));
  }
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<std::size_t> chosen =
        select_new_features(candidates, kWidth, kHeight, 20, rng);
    ASSERT_EQ(chosen.size(), 20u);
    const std::set<std::size_t> distinct(chosen.begin(), chosen.end());
    EXPECT_EQ(distinct.size(), 20u);
    EXPECT_LT(*distinct.rbegin(), 30u);
  }
  // Fewer candidates than wanted: all of them, once each.
  std::vector<std::size_t> all = select_new_features(candidates, kWidth, kHeight, 50, rng);
  std::sort(all.begin(), all.end());
  std::vector<std::size_t> expected(30);
  for (std::size_t i = 0; i < 30; ++i) {
    expected[i] = i;
  }
  EXPECT_EQ(all, expected);
  // None wanted, or none to choose from.
  EXPECT_TRUE(select_new_features(candidates, kWidth, kHeight, 0, rng).empty());
  EXPECT_TRUE(select_new_features({}, kWidth, kHeight, 5, rng).empty());
}

TEST(MapManagement, SelectionIsReproducibleAndHandlesOddInput) {
  const std::vector<Vec2> candidates = {Vec2(10, 10), Vec2(88, 72), Vec2(170, 5), Vec2(40, 100)};
  core::RandomSource a(604);
  core::RandomSource b(604);
  EXPECT_EQ(select_new_features(candidates, kWidth, kHeight, 3, a),
            select_new_features(candidates, kWidth, kHeight, 3, b));
  // Far outside the image every weight underflows to 0: still a valid uniform draw.
  const std::vector<Vec2> far = {Vec2(1e6, 1e6), Vec2(-1e6, 1e6), Vec2(1e6, -1e6)};
  const std::vector<std::size_t> chosen = select_new_features(far, kWidth, kHeight, 3, a);
  EXPECT_EQ(std::set<std::size_t>(chosen.begin(), chosen.end()).size(), 3u);
  const std::vector<Vec2> nan = {Vec2(std::nan(""), 1.0)};
  EXPECT_THROW(select_new_features(nan, kWidth, kHeight, 1, a), std::invalid_argument);
  EXPECT_THROW(select_new_features(candidates, kWidth, -1, 1, a), std::invalid_argument);
}

TEST(MapManagement, InvalidConfigurationNamesTheField) {
  auto expect_error = [](const MapManagementConfig& c, const std::string& field) {
    try {
      validate(c);
      ADD_FAILURE() << "no ConfigError for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  MapManagementConfig c;
  c.min_observed_ratio = 1.5;
  expect_error(c, "min_observed_ratio");
  c = {};
  c.min_observed_ratio = std::nan("");
  expect_error(c, "min_observed_ratio");
  c = {};
  c.min_predictions_to_judge = 0;
  expect_error(c, "min_predictions_to_judge");
  c = {};
  c.target_features = 0;
  expect_error(c, "target_features");
  EXPECT_NO_THROW(validate(MapManagementConfig{}));
}

}  // namespace
}  // namespace ekfslam::filter
