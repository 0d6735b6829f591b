// Keyframes of ekf-fr-lc (loop/keyframe.hpp): when one is taken (moved_enough), what it keeps
// (the strongest keypoints), and the compact descriptors' round trip.

#include "ekfslam/loop/keyframe.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::loop {
namespace {

TEST(Keyframe, MovedEnoughAtTheTranslationOrRotationThreshold) {
  KeyframeConfig config;
  config.translation_m = 0.25;
  config.rotation_rad = 0.2;
  const core::Pose last{Vec3(1.0, 2.0, 3.0), core::quat_from_rotation_vector(Vec3(0.1, 0.2, 0.3))};
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  const auto moved = [&](double m, double rad) {
    return core::Pose{last.t + m * Vec3(0.6, 0.0, 0.8),
                      core::quat_multiply(last.q, core::quat_from_rotation_vector(rad * axis))};
  };
  EXPECT_FALSE(moved_enough(last, last, config));
  EXPECT_FALSE(moved_enough(last, moved(0.24, 0.0), config));
  EXPECT_TRUE(moved_enough(last, moved(0.26, 0.0), config));
  EXPECT_FALSE(moved_enough(last, moved(0.0, 0.19), config));
  EXPECT_TRUE(moved_enough(last, moved(0.0, 0.21), config));
  EXPECT_FALSE(moved_enough(last, moved(0.2, 0.15), config));  // neither threshold alone
  EXPECT_TRUE(moved_enough(last, moved(0.3, 0.3), config));
  // The same rotation seen from the other side (q and −q are one rotation).
  core::Pose flipped = moved(0.0, 0.1);
  flipped.q = -flipped.q;
  EXPECT_FALSE(moved_enough(last, flipped, config));
}

frontend::Descriptors float_descriptors(std::size_t rows, std::size_t dim, bool integers,
                                        core::RandomSource& rng) {
  frontend::Descriptors d(frontend::DescriptorKind::float_l2, dim);
  std::vector<float> row(dim);
  for (std::size_t r = 0; r < rows; ++r) {
    for (float& v : row) {
      v = integers ? static_cast<float>(std::floor(rng.uniform(0.0, 181.0)))
                   : static_cast<float>(rng.uniform(-0.3, 0.7));
    }
    d.push_back_floats(row.data());
  }
  return d;
}

TEST(CompactDescriptors, SiftLikeIntegersRoundTripExactly) {
  // SIFT's values are integers in 0..255 (OpenCV saturates them to bytes); here 0..180, so
  // the keyframe's range is not 0..255 and must not set the scale.
  core::RandomSource rng(5);
  const frontend::Descriptors d = float_descriptors(40, 128, /*integers=*/true, rng);
  const std::vector<std::size_t> rows = {3, 0, 39, 17};
  const CompactDescriptors c(d, rows);
  ASSERT_EQ(c.size(), rows.size());
  EXPECT_EQ(c.bytes(), rows.size() * 128);
  const frontend::Descriptors back = c.expand();
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back.kind(), frontend::DescriptorKind::float_l2);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < 128; ++k) {
      EXPECT_EQ(back.float_row(i)[k], d.float_row(rows[i])[k]) << i << ", " << k;
    }
  }
}

TEST(CompactDescriptors, OtherFloatsWithinHalfAStep) {
  core::RandomSource rng(6);
  const frontend::Descriptors d = float_descriptors(20, 32, /*integers=*/false, rng);
  std::vector<std::size_t> rows(20);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i] = i;
  }
  const frontend::Descriptors back = CompactDescriptors(d, rows).expand();
  ASSERT_EQ(back.size(), rows.size());
  const double step = 1.0 / 255.0;  // the values span at most [−0.3, 0.7]
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < 32; ++k) {
      EXPECT_LE(std::abs(back.float_row(i)[k] - d.float_row(i)[k]), 0.5 * step + 1e-6);
    }
  }
}

TEST(CompactDescriptors, BinaryRowsAsTheyAre) {
  core::RandomSource rng(7);
  frontend::Descriptors d(frontend::DescriptorKind::binary_hamming, 32);
  std::vector<std::uint8_t> row(32);
  for (int r = 0; r < 5; ++r) {
    for (std::uint8_t& v : row) {
      v = static_cast<std::uint8_t>(rng.uniform(0.0, 255.99));
    }
    d.push_back_bytes(row.data());
  }
  const frontend::Descriptors back = CompactDescriptors(d, {4, 1}).expand();
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.kind(), frontend::DescriptorKind::binary_hamming);
  for (std::size_t k = 0; k < 32; ++k) {
    EXPECT_EQ(back.byte_row(0)[k], d.byte_row(4)[k]);
    EXPECT_EQ(back.byte_row(1)[k], d.byte_row(1)[k]);
  }
  EXPECT_EQ(CompactDescriptors().size(), 0u);
  EXPECT_EQ(CompactDescriptors().expand().size(), 0u);
}

TEST(Keyframe, KeepsTheStrongestKeypointsWithTheirDescriptors) {
  core::RandomSource rng(8);
  frontend::FrameFeatures features;
  features.descriptors = float_descriptors(300, 128, /*integers=*/true, rng);
  for (std::size_t i = 0; i < 300; ++i) {
    frontend::Keypoint kp;
    kp.p_cam = Vec3(static_cast<double>(i), 0.0, 1.0);
    kp.response = static_cast<float>((i * 37) % 300);  // a permutation of 0..299
    features.keypoints.push_back(kp);
  }
  KeyframeConfig config;
  config.max_keypoints = 150;
  const core::Pose T{Vec3(1, 2, 3), core::quat_identity()};
  const Keyframe kf = make_keyframe(features, T, config);
  ASSERT_EQ(kf.p_cam.size(), 150u);
  ASSERT_EQ(kf.descriptors.size(), 150u);
  EXPECT_EQ(kf.T_world_cam.t, T.t);
  const frontend::Descriptors back = kf.descriptors.expand();
  for (std::size_t i = 0; i < kf.p_cam.size(); ++i) {
    const auto src = static_cast<std::size_t>(kf.p_cam[i].x());
    EXPECT_GE(features.keypoints[src].response, 150.0f);  // among the strongest half
    EXPECT_EQ(back.float_row(i)[0], features.descriptors.float_row(src)[0]);
    EXPECT_EQ(back.float_row(i)[127], features.descriptors.float_row(src)[127]);
  }
  // Memory: 150 × (12 bytes of point + 128 of descriptor) plus the struct.
  EXPECT_EQ(kf.memory_bytes(), sizeof(Keyframe) + 150 * (12 + 128));
  // Fewer keypoints than the cap: all of them, in order.
  config.max_keypoints = 500;
  EXPECT_EQ(make_keyframe(features, T, config).p_cam.size(), 300u);
}

}  // namespace
}  // namespace ekfslam::loop
