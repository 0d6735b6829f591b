// The online range-noise estimate (frontend/range_noise.hpp) and the robust window both noise
// estimates share (frontend/residual_window.hpp).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "ekfslam/camera/point_noise.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/range_noise.hpp"
#include "ekfslam/frontend/residual_window.hpp"
#include "feature_scenes.hpp"

namespace ekfslam::frontend {
namespace {

TEST(ResidualWindow, RecoversTheVarianceOfChiSquareDrawsOfAnyDof) {
  core::RandomSource rng(3);
  for (const int dof : {1, 2, 3}) {
    for (const double v : {0.01, 1.0, 40.0}) {
      ResidualWindow window(5000, dof);
      std::vector<double> r;
      for (int i = 0; i < 5000; ++i) {
        double x = 0.0;
        for (int k = 0; k < dof; ++k) {
          x += std::pow(rng.normal(0.0, std::sqrt(v)), 2);
        }
        r.push_back(x);
      }
      window.add(r);
      EXPECT_NEAR(window.variance(), v, 0.06 * v) << "dof " << dof << " v " << v;
    }
  }
}

TEST(ResidualWindow, KeepsTheLastResidualsAndIgnoresNonFiniteOnes) {
  ResidualWindow window(4, 1.0);
  EXPECT_EQ(window.variance(), 0.0);
  const std::vector<double> first = {1e6, 1e6, std::numeric_limits<double>::infinity(),
                                     std::numeric_limits<double>::quiet_NaN()};
  window.add(first);
  EXPECT_EQ(window.size(), 2u);
  const std::vector<double> second = {0.5, 0.5, 0.5, 0.5};  // overwrites both 1e6
  window.add(second);
  EXPECT_EQ(window.size(), 4u);
  // Four equal residuals: every one is below the gate, so v is their mean over the truncated
  // χ²₁'s mean, (0.99 − 2 f₃(g)) / 0.99 with g = χ²₁(0.99) = 6.6349 and f₃(x) = √x e^(−x/2) /
  // √(2π).
  const double g = 6.634896601021214;
  const double f3 = std::sqrt(g) * std::exp(-0.5 * g) / std::sqrt(2.0 * std::numbers::pi);
  EXPECT_NEAR(window.variance(), 0.5 / ((0.99 - 2.0 * f3) / 0.99), 1e-9);
  EXPECT_THROW(ResidualWindow(0, 1.0), std::invalid_argument);
  EXPECT_THROW(ResidualWindow(10, 0.0), std::invalid_argument);
}

struct PairedFrames {
  FrameFeatures previous;
  FrameFeatures current;
  std::vector<Match> matches;
  core::Pose T_prev_cur;
};

/// `n` points 1–4 m in front of camera k−1, seen from camera k, each keypoint at its true pixel
/// with its point-noise model's covariance (radial range) and its range drawn with `scale`
/// times the model's σ_range.
PairedFrames paired_frames(std::size_t n, double scale, std::uint64_t seed) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  const camera::PointNoiseConfig noise;
  core::RandomSource rng(seed);
  PairedFrames f;
  f.T_prev_cur.t = Vec3(0.05, -0.01, 0.03);
  f.T_prev_cur.q = core::quat_from_rotation_vector(Vec3(0.01, 0.04, -0.02));
  const core::Pose T_cur_prev = core::inverse(f.T_prev_cur);
  const auto keypoint = [&](const Vec2& pixel, double range) {
    const double noisy = range + rng.normal(0.0, scale * camera::range_sigma_m(range, noise));
    const auto point =
        camera::camera_point_from_pixel(camera, pixel, noisy, camera::RangeType::radial, noise);
    Keypoint kp;
    kp.pixel = pixel;
    kp.p_cam = point->p_cam;
    kp.p_cam_covariance = point->covariance;
    kp.range = noisy;
    return kp;
  };
  while (f.matches.size() < n) {
    const Vec2 pixel(rng.uniform(20.0, 300.0), rng.uniform(20.0, 220.0));
    const double range = rng.uniform(1.0, 4.0);
    const Vec3 p_prev = *camera.back_project(pixel, range, camera::RangeType::radial);
    const Vec3 p_cur = T_cur_prev.transform(p_prev);
    const std::optional<Vec2> seen = camera.project(p_cur);
    if (!seen) {
      continue;
    }
    f.matches.push_back({f.previous.keypoints.size(), f.current.keypoints.size(), 0.0});
    f.previous.keypoints.push_back(keypoint(pixel, range));
    f.current.keypoints.push_back(keypoint(*seen, p_cur.norm()));
  }
  return f;
}

TEST(RayResiduals, AreZeroWithoutNoiseAndTheNormalizedRayErrorOtherwise) {
  PairedFrames f = paired_frames(20, 0.0, 1);
  for (const double r : ray_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur)) {
    EXPECT_LT(r, 1e-18);
  }
  Keypoint& b = f.current.keypoints[3];
  const Vec3 u = b.p_cam.normalized();
  b.p_cam += 0.05 * u;  // 5 cm further along its ray
  const Keypoint& a = f.previous.keypoints[f.matches[3].previous];
  const Mat3 R = core::rotation_matrix(core::inverse(f.T_prev_cur).q);
  const double variance = u.dot((b.p_cam_covariance + R * a.p_cam_covariance * R.transpose()) * u);
  const std::vector<double> r = ray_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur);
  ASSERT_EQ(r.size(), 20u);
  EXPECT_NEAR(r[3], 0.05 * 0.05 / variance, 1e-9 * r[3]);
  f.matches.push_back({0, 99, 0.0});
  EXPECT_THROW(static_cast<void>(ray_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur)),
               std::invalid_argument);
}

double estimate(double scale, double outlier_fraction, std::uint64_t seed) {
  RangeNoiseConfig config;
  config.enabled = true;
  RangeNoiseEstimator estimator(config);
  core::RandomSource rng(seed + 100);
  for (std::uint64_t step = 0; step < 20; ++step) {
    PairedFrames f = paired_frames(100, scale, seed + step);
    for (Keypoint& kp : f.current.keypoints) {
      if (rng.uniform(0.0, 1.0) < outlier_fraction) {
        kp.p_cam *= rng.uniform(0.7, 1.3);  // a wrong match, another depth
      }
    }
    estimator.add(ray_residuals_sq(f.previous, f.current, f.matches, f.T_prev_cur));
  }
  EXPECT_EQ(estimator.residuals(), 2000u);  // the window
  return estimator.scale();
}

TEST(RangeNoiseEstimator, RecoversTheScaleOfTheSimulatedRangeNoise) {
  for (const double scale : {0.3, 1.0, 3.0}) {
    EXPECT_NEAR(estimate(scale, 0.0, 7), scale, 0.06 * scale) << "scale " << scale;
  }
}

TEST(RangeNoiseEstimator, WrongMatchesMoveItLittle) {
  EXPECT_NEAR(estimate(1.0, 0.1, 11), 1.0, 0.12);
}

TEST(RangeNoiseEstimator, IsOneUntilEnoughResidualsThenClamped) {
  RangeNoiseConfig config;
  config.enabled = true;
  config.min_residuals = 10;
  config.window = 20;
  config.max_scale = 3.0;
  RangeNoiseEstimator estimator(config);
  estimator.add(std::vector<double>(9, 0.01));
  EXPECT_EQ(estimator.scale(), 1.0);
  estimator.add(std::vector<double>(20, 1e6));
  EXPECT_EQ(estimator.scale(), 3.0);
  estimator.add(std::vector<double>(20, 1e-12));
  EXPECT_EQ(estimator.scale(), config.min_scale);
}

TEST(RangeNoiseEstimator, DisabledStaysAtOne) {
  RangeNoiseConfig config;
  config.min_residuals = 1;
  RangeNoiseEstimator estimator(config);
  estimator.add(std::vector<double>(500, 9.0));
  EXPECT_EQ(estimator.scale(), 1.0);
  EXPECT_EQ(estimator.residuals(), 0u);
}

TEST(RangeNoiseEstimator, RejectsInvalidConfigurations) {
  RangeNoiseConfig config;
  config.min_residuals = config.window + 1;
  EXPECT_THROW(RangeNoiseEstimator{config}, ConfigError);
  config = RangeNoiseConfig{};
  config.max_scale = 0.5 * config.min_scale;
  EXPECT_THROW(RangeNoiseEstimator{config}, ConfigError);
  config = RangeNoiseConfig{};
  config.min_scale = 0.0;
  EXPECT_THROW(RangeNoiseEstimator{config}, ConfigError);
}

TEST(WithRayNoiseScaled, ScalesTheRayVarianceAndKeepsTheLateralOne) {
  const camera::PinholeCamera camera(test::scene_intrinsics());
  const auto point = camera::camera_point_from_pixel(camera, Vec2(40.0, 200.0), 3.0,
                                                     camera::RangeType::z_depth, {});
  ASSERT_TRUE(point);
  const Vec3 u = point->p_cam.normalized();
  const Vec3 across = u.cross(Vec3::UnitX()).normalized();
  for (const double scale : {0.2, 1.0, 4.0}) {
    const Mat3 scaled = with_ray_noise_scaled(point->covariance, point->p_cam, scale);
    EXPECT_NEAR(u.dot(scaled * u), scale * scale * u.dot(point->covariance * u), 1e-12);
    EXPECT_NEAR(across.dot(scaled * across), across.dot(point->covariance * across), 1e-12);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat3>(scaled).eigenvalues().minCoeff(), -1e-15);
  }
  EXPECT_EQ(with_ray_noise_scaled(point->covariance, Vec3::Zero(), 3.0), point->covariance);
}

}  // namespace
}  // namespace ekfslam::frontend
