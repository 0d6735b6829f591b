// The online keypoint-noise estimate (frontend/keypoint_noise.hpp): reprojection residuals of
// VRO inlier pairs, and the median estimate of σ from them.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/keypoint_noise.hpp"
#include "feature_scenes.hpp"

namespace ekfslam::frontend {
namespace {

struct PairedFrames {
  FrameFeatures previous;
  FrameFeatures current;
  std::vector<Match> matches;
  core::Pose T_prev_cur;
};

/// `n` points 1.5–4 m in front of camera k−1, seen from camera k (T_prev_cur: a small
/// turn and step); every pixel of both frames is perturbed by N(0, σ²) per axis, and p_cam of
/// frame k−1 is back-projected from its noisy pixel at the true depth.
PairedFrames paired_frames(std::size_t n, double sigma_px, std::uint64_t seed) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  core::RandomSource rng(seed);
  PairedFrames f;
  f.T_prev_cur.t = Vec3(0.05, -0.01, 0.03);
  f.T_prev_cur.q = core::quat_from_rotation_vector(Vec3(0.01, 0.04, -0.02));
  const core::Pose T_cur_prev = core::inverse(f.T_prev_cur);
  while (f.matches.size() < n) {
    const Vec2 pixel(rng.uniform(20.0, 300.0), rng.uniform(20.0, 220.0));
    const double depth = rng.uniform(1.5, 4.0);
    const Vec3 p_prev = *camera.back_project(pixel, depth, camera::RangeType::z_depth);
    const std::optional<Vec2> seen = camera.project(T_cur_prev.transform(p_prev));
    if (!seen) {
      continue;
    }
    Keypoint a;
    a.pixel = pixel + Vec2(rng.normal(0.0, sigma_px), rng.normal(0.0, sigma_px));
    a.p_cam = *camera.back_project(a.pixel, depth, camera::RangeType::z_depth);
    Keypoint b;
    b.pixel = *seen + Vec2(rng.normal(0.0, sigma_px), rng.normal(0.0, sigma_px));
    f.matches.push_back({f.previous.keypoints.size(), f.current.keypoints.size(), 0.0});
    f.previous.keypoints.push_back(a);
    f.current.keypoints.push_back(b);
  }
  return f;
}

TEST(ReprojectionResiduals, AreZeroWithoutNoiseAndThePixelErrorOtherwise) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  PairedFrames f = paired_frames(20, 0.0, 1);
  for (const double r :
       reprojection_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur, camera)) {
    EXPECT_LT(r, 1e-18);
  }
  f.current.keypoints[3].pixel += Vec2(3.0, 4.0);
  const std::vector<double> r =
      reprojection_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur, camera);
  ASSERT_EQ(r.size(), 20u);
  EXPECT_NEAR(r[3], 25.0, 1e-9);
  f.matches.push_back({0, 99, 0.0});
  EXPECT_THROW(static_cast<void>(reprojection_residuals_sq(f.previous, f.current, f.matches,
                                                           f.T_prev_cur, camera)),
               std::invalid_argument);
}

double estimate(double sigma_px, double outlier_fraction, std::uint64_t seed) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  KeypointNoiseEstimator estimator(KeypointNoiseConfig{}, 1.0);
  core::RandomSource rng(seed + 100);
  for (std::uint64_t step = 0; step < 20; ++step) {
    PairedFrames f = paired_frames(100, sigma_px, seed + step);
    for (Keypoint& kp : f.current.keypoints) {
      if (rng.uniform(0.0, 1.0) < outlier_fraction) {
        kp.pixel += Vec2(rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0));  // a wrong match
      }
    }
    estimator.add(
        reprojection_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur, camera));
  }
  EXPECT_EQ(estimator.residuals(), 2000u);  // the window
  return estimator.sigma_px();
}

TEST(KeypointNoiseEstimator, RecoversTheSimulatedPixelNoise) {
  for (const double sigma : {0.2, 0.5, 1.0, 2.5}) {
    EXPECT_NEAR(estimate(sigma, 0.0, 7), sigma, 0.05 * sigma) << "sigma " << sigma;
  }
}

TEST(KeypointNoiseEstimator, WrongMatchesMoveTheMedianLittle) {
  // 10 % of the pairs off by up to 8 px: the mean of |r|² would give σ ≈ 1.7 px.
  EXPECT_NEAR(estimate(0.5, 0.1, 11), 0.5, 0.1);
}

TEST(KeypointNoiseEstimator, HoldsTheInitialSigmaUntilEnoughResidualsAndClamps) {
  KeypointNoiseConfig config;
  config.min_residuals = 10;
  config.window = 20;
  config.max_sigma_px = 3.0;
  KeypointNoiseEstimator estimator(config, 1.0);
  const std::vector<double> small(9, 0.01);
  estimator.add(small);
  EXPECT_EQ(estimator.sigma_px(), 1.0);
  const std::vector<double> huge = {1e6, std::numeric_limits<double>::quiet_NaN()};
  estimator.add(huge);  // the NaN is ignored; 10 residuals, nine of them 0.01
  // The 1e6 is far outside the 99 % gate: v is the mean of the others over the truncated
  // χ²₂'s mean, E[χ²₂ | χ²₂ < 9.21] = (2 − 11.21 · 0.01) / 0.99.
  const double g = -2.0 * std::log(0.01);
  const double v = 0.01 / ((2.0 - (g + 2.0) * 0.01) / 0.99);
  EXPECT_NEAR(estimator.sigma_px(), std::sqrt(0.5 * v), 1e-9);
  const std::vector<double> many(20, 1e6);  // the window is now all 1e6
  estimator.add(many);
  EXPECT_EQ(estimator.sigma_px(), 3.0);
  EXPECT_EQ(estimator.residuals(), 20u);
}

TEST(KeypointNoiseEstimator, DisabledKeepsTheConfiguredSigma) {
  KeypointNoiseConfig config;
  config.enabled = false;
  config.min_residuals = 1;
  KeypointNoiseEstimator estimator(config, 0.7);
  const std::vector<double> r(500, 4.0);
  estimator.add(r);
  EXPECT_EQ(estimator.sigma_px(), 0.7);
  EXPECT_EQ(estimator.residuals(), 0u);
}

TEST(KeypointNoiseEstimator, RejectsInvalidConfigurations) {
  KeypointNoiseConfig config;
  config.min_residuals = config.window + 1;
  EXPECT_THROW(KeypointNoiseEstimator(config, 1.0), ConfigError);
  config = {};
  config.max_sigma_px = config.min_sigma_px;
  EXPECT_THROW(KeypointNoiseEstimator(config, 1.0), ConfigError);
  EXPECT_THROW(KeypointNoiseEstimator({}, 0.0), ConfigError);
}

}  // namespace
}  // namespace ekfslam::frontend
