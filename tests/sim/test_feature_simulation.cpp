// The feature-level simulation: keypoints inside the image at the landmarks' projections,
// noise with the configured statistics, perfect association by descriptor, reproducible from
// the seed, and VRO on it recovering the true motion.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/eval/pose_nees.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::sim {
namespace {


const FeatureScene& scene() {
  static const FeatureScene s{FeatureSceneConfig{}};
  return s;
}

/// The landmark of each keypoint, by its descriptor (looked up by its first value, then
/// checked whole; the scene's rows are distinct).
std::vector<std::size_t> landmark_of_keypoints(const FeatureScene& s,
                                               const frontend::FrameFeatures& features) {
  std::map<float, std::size_t> by_first_value;
  for (std::size_t j = 0; j < s.landmarks().size(); ++j) {
    by_first_value.emplace(s.descriptors().float_row(j)[0], j);
  }
  std::vector<std::size_t> landmarks;
  for (std::size_t i = 0; i < features.keypoints.size(); ++i) {
    const auto it = by_first_value.find(features.descriptors.float_row(i)[0]);
    if (it != by_first_value.end() &&
        features.descriptors.distance(i, s.descriptors(), it->second) == 0.0) {
      landmarks.push_back(it->second);
    }
  }
  return landmarks;
}

TEST(FeatureSimulation, TrajectoryStartsAtTheIdentityAndMovesSmoothly) {
  const FeatureScene& s = scene();
  EXPECT_LT(s.true_pose(0).t.norm(), 1e-12);
  EXPECT_LT(core::rotation_vector(s.true_pose(0).q).norm(), 1e-12);
  for (std::size_t k = 1; k <= 200; ++k) {
    const core::Pose u = core::compose(core::inverse(s.true_pose(k - 1)), s.true_pose(k));
    EXPECT_GT(u.t.norm(), 0.02) << k;
    EXPECT_LT(u.t.norm(), 0.04) << k;
    EXPECT_LT(core::rotation_vector(u.q).norm(), 0.02) << k;  // ~0.6° of turn + wobble
    EXPECT_NEAR(s.timestamp(k) - s.timestamp(k - 1), 0.1, 1e-12);
  }
}

TEST(FeatureSimulation, EveryFrameSeesEnoughLandmarksInsideTheImage) {
  const FeatureScene& s = scene();
  core::RandomSource rng(1);
  for (std::size_t k = 0; k <= 300; k += 25) {
    const frontend::FrameFeatures f = s.observe(k, rng);
    EXPECT_GE(f.keypoints.size(), 100u) << k;
    EXPECT_LE(f.keypoints.size(), 400u) << k;
    ASSERT_EQ(f.descriptors.size(), f.keypoints.size());
    EXPECT_EQ(f.descriptors.dimension(), 128u);
    for (const frontend::Keypoint& kp : f.keypoints) {
      ASSERT_TRUE(s.camera().in_image(kp.pixel)) << kp.pixel.transpose();
      EXPECT_GT(kp.p_cam.z(), 0.0);
      EXPECT_GT(kp.range, 0.3);
      EXPECT_LT(kp.range, 8.0);
      // The 3-D point lies on the keypoint's ray.
      const std::optional<Vec2> reprojected = s.camera().project(kp.p_cam);
      ASSERT_TRUE(reprojected);
      EXPECT_LT((*reprojected - kp.pixel).norm(), 1e-6);
      EXPECT_TRUE(kp.p_cam_covariance.allFinite());
      EXPECT_GT(kp.p_cam_covariance.determinant(), 0.0);
    }
  }
}

TEST(FeatureSimulation, PixelAndRangeNoiseHaveTheConfiguredStatistics) {
  const FeatureScene& s = scene();
  const camera::PointNoiseConfig& noise = s.config().noise;
  core::RandomSource rng(2);
  double sum_u = 0.0, sum_uu = 0.0, sum_r = 0.0, sum_rr = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < 40; ++k) {
    const core::Pose T_cam_world = core::inverse(s.true_pose(k));
    const frontend::FrameFeatures f = s.observe(k, rng);
    const std::vector<std::size_t> landmarks = landmark_of_keypoints(s, f);
    ASSERT_EQ(landmarks.size(), f.keypoints.size());
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      const Vec3 p_cam = T_cam_world.transform(s.landmarks()[landmarks[i]]);
      const Vec2 du = f.keypoints[i].pixel - *s.camera().project(p_cam);
      const double dr =
          (f.keypoints[i].range - p_cam.norm()) / camera::range_sigma_m(p_cam.norm(), noise);
      sum_u += du.x() + du.y();
      sum_uu += du.squaredNorm();
      sum_r += dr;
      sum_rr += dr * dr;
      ++n;
    }
  }
  ASSERT_GT(n, 4000u);
  const double nu = 2.0 * static_cast<double>(n);
  const double nr = static_cast<double>(n);
  const double sigma = noise.pixel_sigma_px;
  EXPECT_NEAR(sum_u / nu, 0.0, 4.0 * sigma / std::sqrt(nu));
  EXPECT_NEAR(sum_uu / nu, sigma * sigma, 0.06 * sigma * sigma);  // ± ~4 SE of a variance
  EXPECT_NEAR(sum_r / nr, 0.0, 4.0 / std::sqrt(nr));
  EXPECT_NEAR(sum_rr / nr, 1.0, 0.09);
}

TEST(FeatureSimulation, SameSeedGivesIdenticalFramesAndAnotherSeedOtherNoise) {
  const FeatureScene& s = scene();
  core::RandomSource a(7), b(7), c(8);
  const frontend::FrameFeatures fa = s.observe(12, a);
  const frontend::FrameFeatures fb = s.observe(12, b);
  const frontend::FrameFeatures fc = s.observe(12, c);
  ASSERT_EQ(fa.keypoints.size(), fb.keypoints.size());
  for (std::size_t i = 0; i < fa.keypoints.size(); ++i) {
    EXPECT_EQ(fa.keypoints[i].pixel, fb.keypoints[i].pixel);
    EXPECT_EQ(fa.keypoints[i].p_cam, fb.keypoints[i].p_cam);
    EXPECT_EQ(fa.descriptors.distance(i, fb.descriptors, i), 0.0);
  }
  ASSERT_FALSE(fc.keypoints.empty());
  EXPECT_NE(fa.keypoints.front().pixel, fc.keypoints.front().pixel);
  // The scene itself comes from its own seed: a second instance is the same.
  const FeatureScene again{FeatureSceneConfig{}};
  EXPECT_EQ(again.landmarks(), s.landmarks());
}

TEST(FeatureSimulation, DescriptorMatchingAssociatesPerfectly) {
  const FeatureScene& s = scene();
  core::RandomSource rng(3);
  const frontend::FrameFeatures previous = s.observe(50, rng);
  const frontend::FrameFeatures current = s.observe(51, rng);
  const std::vector<frontend::Match> matches =
      frontend::match_descriptors(previous.descriptors, current.descriptors, {});
  const std::vector<std::size_t> lp = landmark_of_keypoints(s, previous);
  const std::vector<std::size_t> lc = landmark_of_keypoints(s, current);
  std::size_t common = 0;
  for (const std::size_t j : lc) {
    common += std::count(lp.begin(), lp.end(), j) > 0 ? 1 : 0;
  }
  EXPECT_EQ(matches.size(), common);
  for (const frontend::Match& m : matches) {
    EXPECT_EQ(lp[m.previous], lc[m.current]);
    EXPECT_EQ(m.distance, 0.0);
  }
}

// VRO on the simulated features, as the study runs it. Its bootstrap covariance is
// optimistic here (the RANSAC threshold of 3 cm + 1 % of depth drops ~20 % of the true
// matches, the far points' range noise being of that size, and the bootstrap sees only the
// rest): its pose-change NEES averaged ~12 over these 20 steps against 6 for a consistent
// one — recorded, not asserted.
TEST(FeatureSimulation, VisualRangeOdometryOnItRecoversTheTrueMotion) {
  const FeatureScene& s = scene();
  frontend::VisualRangeOdometry vro(frontend::VroConfig{});
  core::RandomSource noise(4), rng(5);
  constexpr std::size_t kSteps = 20;
  double error_sum = 0.0, nees_sum = 0.0;
  for (std::size_t k = 0; k <= kSteps; ++k) {
    const frontend::VroResult r = vro.process_features(s.observe(k, noise), rng);
    if (k == 0) {
      EXPECT_EQ(r.status, frontend::VroStatus::first_frame);
      continue;
    }
    ASSERT_TRUE(r.ok()) << frontend::to_string(r.status);
    const core::Pose u = core::compose(core::inverse(s.true_pose(k - 1)), s.true_pose(k));
    const Vec6 e = core::minimal_pose_error(r.T_prev_cur, u);
    EXPECT_LT(e.head<3>().norm(), 0.04) << k;  // of 3 cm driven
    EXPECT_LT(e.tail<3>().norm(), 0.015) << k;
    EXPECT_GT(r.inliers, 80u);
    EXPECT_EQ(r.timing.features_ms, 0.0);  // nothing extracted
    error_sum += e.head<3>().norm();
    nees_sum += eval::pose_nees(r.T_prev_cur, r.covariance, u);
  }
  RecordProperty("vro_mean_nees", std::to_string(nees_sum / kSteps));
  EXPECT_LT(error_sum / kSteps, 0.02);
}

TEST(FeatureSimulation, InvalidConfigurationsAreConfigErrors) {
  FeatureSceneConfig c;
  c.max_range_m = c.min_range_m;
  EXPECT_THROW(FeatureScene{c}, ConfigError);
  c = FeatureSceneConfig{};
  c.landmarks = 0;
  EXPECT_THROW(FeatureScene{c}, ConfigError);
  c = FeatureSceneConfig{};
  c.scene_top_m = c.scene_bottom_m;
  EXPECT_THROW(FeatureScene{c}, ConfigError);
}

}  // namespace
}  // namespace ekfslam::sim
