#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/dataset.hpp"
#include "feature_scenes.hpp"
#include "support/test_data.hpp"

namespace ekfslam::frontend {
namespace {

using test::blob_texture;
using test::plane_frame;

using Pair = std::pair<std::size_t, std::size_t>;  // (previous, current)

Descriptors points_2d(const std::vector<std::array<float, 2>>& rows) {
  Descriptors d(DescriptorKind::float_l2, 2);
  for (const auto& row : rows) {
    d.push_back_floats(row.data());
  }
  return d;
}

std::vector<Pair> pairs(const std::vector<Match>& matches) {
  std::vector<Pair> out;
  for (const Match& m : matches) {
    out.emplace_back(m.previous, m.current);
  }
  return out;
}

bool sorted_by_current(const std::vector<Match>& matches) {
  for (std::size_t k = 1; k < matches.size(); ++k) {
    if (matches[k].current < matches[k - 1].current) {
      return false;
    }
  }
  return true;
}

/// The matching rule written out with Descriptors::distance, O(n·m) per query.
std::vector<Pair> reference_matches(const Descriptors& prev, const Descriptors& cur, double ratio) {
  const auto nearest = [](const Descriptors& a, std::size_t i, const Descriptors& b) {
    std::size_t best = 0;
    double d1 = std::numeric_limits<double>::infinity();
    double d2 = d1;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d = a.distance(i, b, j);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = j;
      } else if (d < d2) {
        d2 = d;
      }
    }
    return std::tuple{best, d1, d2};
  };
  std::vector<Pair> out;
  for (std::size_t j = 0; j < cur.size(); ++j) {
    const auto [i, unused1, unused2] = nearest(cur, j, prev);
    const auto [back, d1, d2] = nearest(prev, i, cur);
    if (back == j && d1 < ratio * d2) {
      out.emplace_back(i, j);
    }
  }
  return out;
}

// Hand-built case (2-D float "descriptors"):
//   P0 (0,0) ↔ C0 (0,0.5)            clear pair
//   P1 (10,0): C1 (10,1) at 1, C2 (10,-1.1) at 1.1 → ambiguous, fails ratio 0.8
//   P2 (50,0) and P3 (52,0) both nearest C3 (51.5,0); C3's nearest is P3 → mutual keeps P3
//   C4 (100,0): nearest previous P3, whose nearest is C3 → unmatched
const Descriptors kPrevious = points_2d({{0, 0}, {10, 0}, {50, 0}, {52, 0}});
const Descriptors kCurrent = points_2d({{0, 0.5}, {10, 1}, {10, -1.1}, {51.5, 0}, {100, 0}});

TEST(MatchDescriptors, RatioAndMutualCheckRemoveAmbiguousPairs) {
  const auto matches = match_descriptors(kPrevious, kCurrent, MatchConfig{});
  EXPECT_EQ(pairs(matches), (std::vector<Pair>{{0, 0}, {3, 3}}));
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_NEAR(matches[0].distance, 0.5, 1e-6);
  EXPECT_NEAR(matches[1].distance, 0.5, 1e-6);
}

TEST(MatchDescriptors, WithoutMutualCheckTwoPreviousMayShareACurrent) {
  MatchConfig config;
  config.mutual_check = false;
  const auto matches = match_descriptors(kPrevious, kCurrent, config);
  EXPECT_EQ(pairs(matches), (std::vector<Pair>{{0, 0}, {2, 3}, {3, 3}}));
  EXPECT_NEAR(matches[1].distance, 1.5, 1e-6);
}

TEST(MatchDescriptors, LooserRatioAcceptsTheAmbiguousPair) {
  MatchConfig config;
  config.ratio = 1.0;  // 1 < 1.1
  EXPECT_EQ(pairs(match_descriptors(kPrevious, kCurrent, config)),
            (std::vector<Pair>{{0, 0}, {1, 1}, {3, 3}}));
}

TEST(MatchDescriptors, ExactDuplicatesAreAmbiguous) {
  const Descriptors prev = points_2d({{1, 1}});
  const Descriptors cur = points_2d({{1, 1}, {1, 1}, {5, 5}});
  MatchConfig config;
  config.ratio = 1.0;
  EXPECT_TRUE(match_descriptors(prev, cur, config).empty());
}

TEST(MatchDescriptors, OneCandidateIsAcceptedWithoutRatio) {
  const Descriptors prev = points_2d({{0, 0}, {3, 0}, {9, 0}});
  const Descriptors cur = points_2d({{2.5, 0}});
  EXPECT_EQ(pairs(match_descriptors(prev, cur, MatchConfig{})), (std::vector<Pair>{{1, 0}}));
  // The other way round the ratio test applies: 0.5 < 0.8 · 2.5.
  EXPECT_EQ(pairs(match_descriptors(cur, prev, MatchConfig{})), (std::vector<Pair>{{0, 1}}));
}

TEST(MatchDescriptors, HammingMatchesBitStrings) {
  Descriptors prev(DescriptorKind::binary_hamming, 4);
  Descriptors cur(DescriptorKind::binary_hamming, 4);
  const std::array<std::uint8_t, 4> a{0x00, 0x00, 0x00, 0x00};
  const std::array<std::uint8_t, 4> b{0xFF, 0xFF, 0xFF, 0xFF};
  const std::array<std::uint8_t, 4> a1{0x01, 0x00, 0x00, 0x00};  // 1 bit from a
  const std::array<std::uint8_t, 4> b3{0xFF, 0xFF, 0xFF, 0xF8};  // 3 bits from b
  prev.push_back_bytes(a.data());
  prev.push_back_bytes(b.data());
  cur.push_back_bytes(b3.data());
  cur.push_back_bytes(a1.data());
  const auto matches = match_descriptors(prev, cur, MatchConfig{});
  EXPECT_EQ(pairs(matches), (std::vector<Pair>{{1, 0}, {0, 1}}));
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_DOUBLE_EQ(matches[0].distance, 3.0);
  EXPECT_DOUBLE_EQ(matches[1].distance, 1.0);
}

TEST(MatchDescriptors, AgreesWithAReferenceOnRandomSets) {
  // Current = a permutation of previous with noise, plus distractors; sizes above the
  // matcher's block of 256 rows.
  core::RandomSource rng(7);
  for (const DescriptorKind kind : {DescriptorKind::float_l2, DescriptorKind::binary_hamming}) {
    const std::size_t dim = kind == DescriptorKind::float_l2 ? 128 : 32;
    Descriptors prev(kind, dim);
    Descriptors cur(kind, dim);
    std::vector<std::vector<float>> f_rows;
    std::vector<std::vector<std::uint8_t>> b_rows;
    for (std::size_t i = 0; i < 600; ++i) {
      std::vector<float> f(dim);
      std::vector<std::uint8_t> b(dim);
      for (std::size_t k = 0; k < dim; ++k) {
        f[k] = static_cast<float>(std::floor(rng.uniform(0.0, 256.0)));
        b[k] = static_cast<std::uint8_t>(rng.uniform_index(256));
      }
      kind == DescriptorKind::float_l2 ? prev.push_back_floats(f.data())
                                       : prev.push_back_bytes(b.data());
      f_rows.push_back(f);
      b_rows.push_back(b);
    }
    for (std::size_t n = 0; n < 500; ++n) {
      const std::size_t i = (n * 7) % 600;  // a permutation of 500 of the rows
      std::vector<float> f = f_rows[i];
      std::vector<std::uint8_t> b = b_rows[i];
      for (std::size_t k = 0; k < dim; ++k) {
        f[k] += static_cast<float>(rng.normal(0.0, 40.0));
        if (rng.uniform() < 0.15) {
          b[k] ^= static_cast<std::uint8_t>(1u << rng.uniform_index(8));
        }
      }
      kind == DescriptorKind::float_l2 ? cur.push_back_floats(f.data())
                                       : cur.push_back_bytes(b.data());
    }
    const auto matches = match_descriptors(prev, cur, MatchConfig{});
    EXPECT_EQ(pairs(matches), reference_matches(prev, cur, 0.8));
    EXPECT_GT(matches.size(), 300u);
    std::size_t correct = 0;
    for (const Match& m : matches) {
      correct += m.previous == (m.current * 7) % 600 ? 1 : 0;
      EXPECT_NEAR(m.distance, prev.distance(m.previous, cur, m.current), 1e-9);
    }
    EXPECT_EQ(correct, matches.size());
  }
}

TEST(MatchDescriptors, EmptyInputsGiveNoMatches) {
  const Descriptors empty_float(DescriptorKind::float_l2, 2);
  const Descriptors empty_default;
  EXPECT_TRUE(match_descriptors(empty_float, kCurrent, MatchConfig{}).empty());
  EXPECT_TRUE(match_descriptors(kPrevious, empty_float, MatchConfig{}).empty());
  EXPECT_TRUE(match_descriptors(empty_default, empty_default, MatchConfig{}).empty());
}

TEST(MatchDescriptors, MismatchedLayoutsAreProgrammingErrors) {
  Descriptors bytes(DescriptorKind::binary_hamming, 2);
  const std::array<std::uint8_t, 2> row{1, 2};
  bytes.push_back_bytes(row.data());
  Descriptors wide(DescriptorKind::float_l2, 3);
  const std::array<float, 3> frow{1, 2, 3};
  wide.push_back_floats(frow.data());
  EXPECT_THROW(match_descriptors(kPrevious, bytes, MatchConfig{}), std::invalid_argument);
  EXPECT_THROW(match_descriptors(kPrevious, wide, MatchConfig{}), std::invalid_argument);
}

TEST(MatchDescriptors, InvalidRatioIsAConfigError) {
  for (const double ratio : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    MatchConfig config;
    config.ratio = ratio;
    EXPECT_THROW(match_descriptors(kPrevious, kCurrent, config), ConfigError) << ratio;
  }
}

// --- on images ----------------------------------------------------------------------------

void expect_shift_recovered(FeatureType type) {
  const cv::Mat image = blob_texture(20240611);
  const cv::Point2d shift(3.5, -2.25);
  cv::Mat shifted;
  const cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, shift.x, 0, 1, shift.y);
  cv::warpAffine(image, shifted, A, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);

  FeatureConfig config;
  config.type = type;
  FeatureExtractor extractor(config);
  const FrameFeatures prev = extractor.extract(plane_frame(image));
  const FrameFeatures cur = extractor.extract(plane_frame(shifted));
  const auto matches = match_descriptors(prev.descriptors, cur.descriptors, MatchConfig{});

  ASSERT_GT(matches.size(), 100u);
  EXPECT_TRUE(sorted_by_current(matches));
  std::size_t correct = 0;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(matches[k - 1].current, matches[k].current);  // mutual: each current once
    }
    const Vec2 d =
        cur.keypoints[matches[k].current].pixel - prev.keypoints[matches[k].previous].pixel;
    // SIFT localizes to a fraction of a pixel; ORB to a pixel of its pyramid level
    // (scale 1.2 per level), on each image.
    const double tolerance = type == FeatureType::sift
                                 ? 1.0
                                 : 1.5 * std::pow(1.2, prev.keypoints[matches[k].previous].octave);
    correct += (d - Vec2(shift.x, shift.y)).norm() < tolerance ? 1 : 0;
  }
  EXPECT_GT(static_cast<double>(correct), 0.9 * static_cast<double>(matches.size()))
      << correct << " of " << matches.size();
}

TEST(MatchDescriptorsOnImages, SiftRecoversAShift) {
  expect_shift_recovered(FeatureType::sift);
}
TEST(MatchDescriptorsOnImages, OrbRecoversAShift) {
  expect_shift_recovered(FeatureType::orb);
}

TEST(MatchDescriptorsRealData, ConsecutiveSevenScenesFramesMatch) {
  EKFSLAM_REQUIRE_SHARED_DATA(dir, "7scenes_1000");
  const auto dataset = io::open_dataset(dir);
  FeatureExtractor extractor(FeatureConfig{});
  const FrameFeatures prev = extractor.extract(dataset->frame(0));
  const FrameFeatures cur = extractor.extract(dataset->frame(1));
  EXPECT_GT(prev.keypoints.size(), 200u);
  EXPECT_GT(cur.keypoints.size(), 200u);
  const auto matches = match_descriptors(prev.descriptors, cur.descriptors, MatchConfig{});
  EXPECT_GT(matches.size(), 100u);
  // 1/30 s apart: most matched points barely move in 3-D.
  std::size_t close = 0;
  for (const Match& m : matches) {
    const double d = (cur.keypoints[m.current].p_cam - prev.keypoints[m.previous].p_cam).norm();
    close += d < 0.05 ? 1 : 0;
  }
  EXPECT_GT(static_cast<double>(close), 0.8 * static_cast<double>(matches.size()))
      << close << " of " << matches.size();
}

TEST(MatchDescriptorsRealData, Sr4000BurstMatchesInPlace) {
  EKFSLAM_REQUIRE_SHARED_DATA(dir, "sr4000_samples/Y1");
  const auto dataset = io::open_dataset(dir);
  FeatureExtractor extractor(FeatureConfig{});
  const FrameFeatures prev = extractor.extract(dataset->frame(0));
  const FrameFeatures cur = extractor.extract(dataset->frame(1));
  const auto matches = match_descriptors(prev.descriptors, cur.descriptors, MatchConfig{});
  EXPECT_GT(matches.size(), 20u);
  // The camera is nearly static within a burst.
  std::size_t still = 0;
  for (const Match& m : matches) {
    still += (cur.keypoints[m.current].pixel - prev.keypoints[m.previous].pixel).norm() < 1.5;
  }
  EXPECT_GT(static_cast<double>(still), 0.8 * static_cast<double>(matches.size()))
      << still << " of " << matches.size();
}

}  // namespace
}  // namespace ekfslam::frontend
