#include "ekfslam/frontend/guided_matching.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "feature_scenes.hpp"

namespace ekfslam::frontend {
namespace {

using Pair = std::pair<std::size_t, std::size_t>;  // (previous, current)

Descriptors rows_2d(const std::vector<std::array<float, 2>>& rows) {
  Descriptors d(DescriptorKind::float_l2, 2);
  for (const auto& row : rows) {
    d.push_back_floats(row.data());
  }
  return d;
}

std::vector<Keypoint> at_pixels(const std::vector<Vec2>& pixels) {
  std::vector<Keypoint> keypoints;
  for (const Vec2& pixel : pixels) {
    Keypoint k;
    k.pixel = pixel;
    keypoints.push_back(k);
  }
  return keypoints;
}

std::vector<Pair> pairs(const std::vector<Match>& matches) {
  std::vector<Pair> out;
  for (const Match& m : matches) {
    out.emplace_back(m.previous, m.current);
  }
  return out;
}

GuidedMatchConfig radius(double radius_px, double ratio = 0.8) {
  return {radius_px, ratio};
}

TEST(GuidedMatching, MatchesOnlyWithinTheRadiusOfThePrediction) {
  // One reference descriptor, predicted at (50, 50); the same descriptor in the current
  // frame at distances 6 (inside a 10 px radius), 10 (on it) and 14 px (outside).
  const Descriptors previous = rows_2d({{1.0f, 0.0f}});
  const Descriptors current = rows_2d({{1.0f, 0.0f}});
  const std::vector<PixelPrediction> predicted{{0, Vec2(50.0, 50.0)}};
  for (const auto& [offset, expected] :
       std::vector<std::pair<double, bool>>{{6.0, true}, {10.0, true}, {14.0, false}}) {
    const auto keypoints = at_pixels({Vec2(50.0 + offset, 50.0)});
    const auto matches = match_guided(predicted, previous, keypoints, current, radius(10.0));
    EXPECT_EQ(matches.size(), expected ? 1u : 0u) << "offset " << offset;
  }
}

TEST(GuidedMatching, TheWindowDisambiguatesTwinDescriptors) {
  // Reference 0 and 1 predicted 100 px apart; the current frame has both descriptors twice,
  // once near each prediction: globally every pair ties, within the windows none does.
  const Descriptors previous = rows_2d({{1.0f, 0.0f}, {0.0f, 1.0f}});
  const Descriptors current = rows_2d({{0.0f, 1.0f}, {1.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}});
  const auto keypoints =
      at_pixels({Vec2(12.0, 10.0), Vec2(13.0, 10.0), Vec2(110.0, 12.0), Vec2(111.0, 12.0)});
  const std::vector<PixelPrediction> predicted{{0, Vec2(10.0, 10.0)}, {1, Vec2(110.0, 10.0)}};
  const auto matches = match_guided(predicted, previous, keypoints, current, radius(20.0));
  EXPECT_EQ(pairs(matches), (std::vector<Pair>{{0, 1}, {1, 3}}));
  for (const Match& m : matches) {
    EXPECT_DOUBLE_EQ(m.distance, 0.0);
  }
  // A window that takes in both pairs: every match ties again.
  EXPECT_TRUE(match_guided(predicted, previous, keypoints, current, radius(150.0)).empty());
}

TEST(GuidedMatching, TheRatioTestIsAmongTheWindowsCandidates) {
  // Reference (0, 0) predicted at (0, 0); candidates in the window at descriptor distance
  // 1 and `second`; a far keypoint at distance 1.01 outside the window never counts.
  const Descriptors previous = rows_2d({{0.0f, 0.0f}});
  const std::vector<PixelPrediction> predicted{{0, Vec2::Zero()}};
  for (const auto& [second, accepted] :
       std::vector<std::pair<float, bool>>{{1.1f, false}, {1.3f, true}}) {
    const Descriptors current = rows_2d({{1.0f, 0.0f}, {0.0f, second}, {1.01f, 0.0f}});
    const auto keypoints = at_pixels({Vec2(3.0, 0.0), Vec2(-3.0, 0.0), Vec2(200.0, 0.0)});
    const auto matches = match_guided(predicted, previous, keypoints, current, radius(10.0));
    if (accepted) {
      EXPECT_EQ(pairs(matches), (std::vector<Pair>{{0, 0}})) << "second " << second;
    } else {
      EXPECT_TRUE(matches.empty()) << "second " << second;
    }
  }
  // A lone candidate has nothing to be compared with: accepted (RANSAC verifies).
  const Descriptors lone = rows_2d({{5.0f, 0.0f}});
  EXPECT_EQ(
      match_guided(predicted, previous, at_pixels({Vec2(1.0, 1.0)}), lone, radius(10.0)).size(),
      1u);
  // Ratio 1 rejects an exact tie.
  const Descriptors tie = rows_2d({{1.0f, 0.0f}, {0.0f, 1.0f}});
  EXPECT_TRUE(match_guided(predicted, previous, at_pixels({Vec2(1.0, 0.0), Vec2(0.0, 1.0)}), tie,
                           radius(10.0, 1.0))
                  .empty());
}

TEST(GuidedMatching, IsOneToOneKeepingTheNearestDescriptor) {
  // References 0 and 1, predicted 4 px apart, both pick current 0 (their only candidate);
  // reference 1's descriptor is nearer (0.1 against 1), so it keeps it.
  const Descriptors previous = rows_2d({{0.0f, 0.0f}, {0.9f, 0.0f}, {5.0f, 5.5f}});
  const Descriptors current = rows_2d({{1.0f, 0.0f}, {5.0f, 5.0f}});
  const auto keypoints = at_pixels({Vec2(0.0, 0.0), Vec2(100.0, 0.0)});
  const std::vector<PixelPrediction> predicted{
      {0, Vec2(2.0, 0.0)}, {1, Vec2(-2.0, 0.0)}, {2, Vec2(100.0, 2.0)}, {1, Vec2(100.0, -2.0)}};
  // Reference 2 and a second prediction of reference 1 (each prediction is matched on its
  // own) both pick current 1: reference 2 is nearer (0.5 against √(4.1² + 5²) ≈ 6.5).
  const auto matches = match_guided(predicted, previous, keypoints, current, radius(5.0));
  EXPECT_EQ(pairs(matches), (std::vector<Pair>{{1, 0}, {2, 1}}));
  for (std::size_t a = 0; a < matches.size(); ++a) {
    for (std::size_t b = a + 1; b < matches.size(); ++b) {
      EXPECT_NE(matches[a].current, matches[b].current);
    }
  }
  // Equal distances: the lower reference index wins whatever the order of the predictions.
  const Descriptors twins = rows_2d({{1.0f, 0.0f}, {-1.0f, 0.0f}});
  const Descriptors middle = rows_2d({{0.0f, 0.0f}});
  const auto one = at_pixels({Vec2::Zero()});
  const std::vector<PixelPrediction> ab{{0, Vec2::Zero()}, {1, Vec2::Zero()}};
  const std::vector<PixelPrediction> ba{{1, Vec2::Zero()}, {0, Vec2::Zero()}};
  EXPECT_EQ(pairs(match_guided(ab, twins, one, middle, radius(1.0))), (std::vector<Pair>{{0, 0}}));
  EXPECT_EQ(pairs(match_guided(ba, twins, one, middle, radius(1.0))), (std::vector<Pair>{{0, 0}}));
}

TEST(GuidedMatching, RejectsBadConfigurationsAndInputs) {
  const Descriptors previous = rows_2d({{0.0f, 0.0f}});
  const Descriptors current = rows_2d({{0.0f, 0.0f}});
  const auto keypoints = at_pixels({Vec2::Zero()});
  const std::vector<PixelPrediction> predicted{{0, Vec2::Zero()}};
  EXPECT_THROW((void)match_guided(predicted, previous, keypoints, current, radius(0.0)),
               ConfigError);
  EXPECT_THROW((void)match_guided(predicted, previous, keypoints, current, radius(5.0, 1.5)),
               ConfigError);
  const std::vector<PixelPrediction> out_of_range{{1, Vec2::Zero()}};
  EXPECT_THROW((void)match_guided(out_of_range, previous, keypoints, current, radius(5.0)),
               std::out_of_range);
  EXPECT_THROW((void)match_guided(predicted, previous, at_pixels({}), current, radius(5.0)),
               std::invalid_argument);
  Descriptors wide(DescriptorKind::float_l2, 3);
  const std::array<float, 3> row{0.0f, 0.0f, 0.0f};
  wide.push_back_floats(row.data());
  EXPECT_THROW((void)match_guided(predicted, previous, keypoints, wide, radius(5.0)),
               std::invalid_argument);
  EXPECT_TRUE(match_guided({}, previous, keypoints, current, radius(5.0)).empty());
}

TEST(GuidedMatching, PredictsPixelsUnderTheMotion) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  std::vector<Keypoint> reference(3);
  reference[0].p_cam = Vec3(0.0, 0.0, 2.0);   // on the optical axis
  reference[1].p_cam = Vec3(0.5, -0.2, 2.5);  // off it
  reference[2].p_cam = Vec3(0.0, 0.0, 0.05);  // behind the camera once it moves 0.1 m ahead
  // The identity: each point where the camera sees it now.
  const auto still = predict_pixels(reference, core::Pose{}, camera);
  ASSERT_EQ(still.size(), 3u);
  for (const PixelPrediction& p : still) {
    EXPECT_LT((p.pixel - *camera.project(reference[p.previous].p_cam)).norm(), 1e-12);
  }
  // The camera 0.1 m to the right and 0.1 m ahead: the points move left and out from the
  // centre; the point 5 cm ahead is now behind it.
  core::Pose moved;
  moved.t = Vec3(0.1, 0.0, 0.1);
  const auto predicted = predict_pixels(reference, moved, camera);
  ASSERT_EQ(predicted.size(), 2u);
  EXPECT_EQ(predicted[0].previous, 0u);
  EXPECT_EQ(predicted[1].previous, 1u);
  const auto k = test::scene_intrinsics();
  EXPECT_NEAR(predicted[0].pixel.x(), k.cx + k.fx * (-0.1 / 1.9), 1e-9);
  EXPECT_NEAR(predicted[0].pixel.y(), k.cy, 1e-9);
  EXPECT_NEAR(predicted[1].pixel.x(), k.cx + k.fx * (0.4 / 2.4), 1e-9);
  EXPECT_NEAR(predicted[1].pixel.y(), k.cy + k.fy * (-0.2 / 2.4), 1e-9);
}

TEST(GuidedMatching, RadiusIsAFractionOfTheImageDiagonal) {
  const camera::PinholeCamera camera(test::scene_intrinsics());  // 320 × 240: diagonal 400
  EXPECT_DOUBLE_EQ(radius_from_diagonal(camera, 0.1), 40.0);
  EXPECT_DOUBLE_EQ(radius_from_diagonal(camera, 0.25), 100.0);
}

}  // namespace
}  // namespace ekfslam::frontend
