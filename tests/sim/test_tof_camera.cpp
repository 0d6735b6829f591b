// The ToF camera model: ray-cast geometry, texture stability, noise statistics, dropouts
// and mixed pixels.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include <opencv2/core.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/sim/tof_camera.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::sim {
namespace {

/// A noise-free pinhole sensor (no blur, no mixed pixels) for geometry checks.
TofCameraConfig ideal_camera() {
  TofCameraConfig c;
  c.intrinsics = sr4000_nominal_intrinsics();
  c.amplitude_gain = 0.0;
  c.read_noise = 0.0;
  c.range_noise_coefficient = 0.0;
  c.blur_sigma_px = 0.0;
  c.mixed_pixel_probability = 0.0;
  c.min_amplitude = 0.0;
  return c;
}

/// The pinhole sensor with the defaults' amplitude and range noise (still no blur: each
/// pixel's noise is its own).
TofCameraConfig noisy_pinhole_camera() {
  TofCameraConfig c = ideal_camera();
  const TofCameraConfig defaults;
  c.amplitude_gain = defaults.amplitude_gain;
  c.read_noise = defaults.read_noise;
  c.range_noise_coefficient = defaults.range_noise_coefficient;
  return c;
}

/// The plane z = distance (a large box face facing −Z), textured.
RayScene wall_at(double distance) {
  RayScene scene;
  scene.add(box_mesh(Vec3(-20, -20, distance), Vec3(20, 20, distance + 1.0)),
            Material{0.5, 0.6, 7});
  scene.commit();
  return scene;
}

TEST(TofCamera, PlaneAtKnownDistanceGivesItsRangeAtEveryPixel) {
  const TofCamera camera(ideal_camera());
  const RayScene scene = wall_at(2.0);
  core::RandomSource rng(1);
  const io::Frame frame = camera.render(scene, core::Pose{}, 0.0, rng);
  int checked = 0;
  for (int v = 0; v < frame.range.rows; ++v) {
    for (int u = 0; u < frame.range.cols; ++u) {
      const auto ray = camera.model().back_project(Vec2(u, v), 1.0, camera::RangeType::radial);
      ASSERT_TRUE(ray);
      const double expected = 2.0 / ray->z();  // radial distance to z = 2
      ASSERT_NEAR(frame.range.at<float>(v, u), expected, 1e-4) << u << "," << v;
      EXPECT_FLOAT_EQ(frame.confidence.at<float>(v, u), 1.0f);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 176 * 144);
}

TEST(TofCamera, TextureStaysOnTheSurfaceWhenTheCameraMoves) {
  // Moving the camera sideways by exactly 4 pixels' worth at the wall shifts the image by 4
  // pixels. Amplitude ∝ albedo · cos³θ / d² for a fronto-parallel plane: divide out cos³θ
  // and the same wall point must give the same albedo in both frames.
  const TofCamera camera(ideal_camera());
  const double d = 2.0, fx = camera.model().intrinsics().fx;
  const RayScene scene = wall_at(d);
  core::RandomSource rng(1);
  core::Pose moved;
  moved.t = Vec3(4.0 * d / fx, 0.0, 0.0);
  const io::Frame a = camera.render(scene, core::Pose{}, 0.0, rng);
  const io::Frame b = camera.render(scene, moved, 0.1, rng);
  const auto albedo_at = [&](const io::Frame& f, int u, int v) {
    const auto ray = camera.model().back_project(Vec2(u, v), 1.0, camera::RangeType::radial);
    return f.intensity.at<std::uint16_t>(v, u) / std::pow(ray->z(), 3);
  };
  double max_rel = 0.0;
  for (int v = 10; v < 134; v += 3) {
    for (int u = 14; u < 170; u += 3) {
      const double pa = albedo_at(a, u, v), pb = albedo_at(b, u - 4, v);
      max_rel = std::max(max_rel, std::abs(pa - pb) / pa);
    }
  }
  // 16-bit rounding of amplitudes of a few hundred, and the texture detail a pixel sees
  // changing slightly with its footprint.
  EXPECT_LT(max_rel, 0.02);
}

TEST(TofCamera, NoiseMatchesTheModel) {
  const TofCameraConfig config = noisy_pinhole_camera();
  const TofCamera noisy(config);
  const TofCamera clean(ideal_camera());
  const RayScene scene = wall_at(1.5);
  core::RandomSource rng(3);
  const io::Frame truth = clean.render(scene, core::Pose{}, 0.0, rng);
  constexpr int kFrames = 400;
  const int u = 50, v = 40;  // one pixel, many frames
  double sum_r = 0, sum_r2 = 0, sum_a = 0, sum_a2 = 0;
  for (int k = 0; k < kFrames; ++k) {
    const io::Frame f = noisy.render(scene, core::Pose{}, 0.0, rng);
    const double dr = f.range.at<float>(v, u) - truth.range.at<float>(v, u);
    const double da = f.intensity.at<std::uint16_t>(v, u) - truth.intensity.at<std::uint16_t>(v, u);
    sum_r += dr, sum_r2 += dr * dr, sum_a += da, sum_a2 += da * da;
  }
  const double a = truth.intensity.at<std::uint16_t>(v, u);
  const double sigma_r = config.range_noise_coefficient * std::sqrt(a + config.background) / a;
  const double sigma_a = std::sqrt(config.amplitude_gain * (a + config.background) +
                                   config.read_noise * config.read_noise);
  const double sd_r = std::sqrt(sum_r2 / kFrames - std::pow(sum_r / kFrames, 2));
  const double sd_a = std::sqrt(sum_a2 / kFrames - std::pow(sum_a / kFrames, 2));
  // 400 samples: the sample standard deviation is within ±10 % of σ (3.5 standard errors).
  EXPECT_NEAR(sd_r / sigma_r, 1.0, 0.12);
  EXPECT_NEAR(sd_a / sigma_a, 1.0, 0.12);
  EXPECT_NEAR(sum_r / kFrames, 0.0, 3.0 * sigma_r / std::sqrt(kFrames));
}

TEST(TofCamera, ScaledSensorNoiseScalesTheMeasuredSigmas) {
  // The defaults' noise (no blur: one pixel's σ) against with_sensor_noise_scaled(·, 3): the
  // range's and the amplitude's sample σ over 400 frames grow 3× (within the sampling error).
  const TofCameraConfig config = noisy_pinhole_camera();
  const RayScene scene = wall_at(1.5);
  const auto sample_sigmas = [&](const TofCameraConfig& c) {
    const TofCamera camera(c);
    core::RandomSource rng(5);
    const io::Frame truth = TofCamera(ideal_camera()).render(scene, core::Pose{}, 0.0, rng);
    double r2 = 0.0, a2 = 0.0;
    constexpr int kFrames = 400;
    for (int k = 0; k < kFrames; ++k) {
      const io::Frame f = camera.render(scene, core::Pose{}, 0.0, rng);
      const double dr = f.range.at<float>(40, 50) - truth.range.at<float>(40, 50);
      const double da =
          f.intensity.at<std::uint16_t>(40, 50) - truth.intensity.at<std::uint16_t>(40, 50);
      r2 += dr * dr;
      a2 += da * da;
    }
    return std::pair{std::sqrt(r2 / kFrames), std::sqrt(a2 / kFrames)};
  };
  const auto [r1, a1] = sample_sigmas(config);
  const auto [r3, a3] = sample_sigmas(with_sensor_noise_scaled(config, 3.0));
  EXPECT_NEAR(r3 / r1, 3.0, 0.5);
  EXPECT_NEAR(a3 / a1, 3.0, 0.5);
  const TofCameraConfig defaults;
  const TofCameraConfig same = with_sensor_noise_scaled(defaults, 1.0);
  EXPECT_EQ(same.amplitude_gain, defaults.amplitude_gain);
  EXPECT_EQ(same.range_noise_coefficient, defaults.range_noise_coefficient);
  EXPECT_THROW((void)with_sensor_noise_scaled(defaults, 0.0), ConfigError);
  EXPECT_THROW((void)with_sensor_noise_scaled(defaults, std::nan("")), ConfigError);
}

TEST(TofCamera, RangeNoiseGrowsAsAmplitudeFalls) {
  TofCameraConfig config;
  const double bright = 2000.0, dim = 200.0;
  const auto sigma = [&](double a) {
    return config.range_noise_coefficient * std::sqrt(a + config.background) / a;
  };
  EXPECT_GT(sigma(dim), 2.0 * sigma(bright));
  // The documented calibration point: 1 cm for an albedo-0.5 floor at 1.5 m, 45°.
  const double a = config.amplitude_at_1m * 0.5 * std::cos(std::numbers::pi / 4) / (1.5 * 1.5);
  EXPECT_NEAR(sigma(a), 0.01, 0.001);
}

TEST(TofCamera, NoReturnFromOpenSkyOrBeyondMaximumRange) {
  const TofCamera camera(ideal_camera());
  core::RandomSource rng(1);
  const RayScene far_wall = wall_at(12.0);  // beyond 10 m
  const io::Frame f = camera.render(far_wall, core::Pose{}, 0.0, rng);
  EXPECT_EQ(cv::countNonZero(f.range), 0);
  EXPECT_EQ(cv::countNonZero(f.confidence), 0);
}

TEST(TofCamera, DimPixelsDropOut) {
  TofCameraConfig config = ideal_camera();
  config.min_amplitude = 1e6;  // nothing is bright enough
  const TofCamera camera(config);
  core::RandomSource rng(1);
  const io::Frame f = camera.render(wall_at(2.0), core::Pose{}, 0.0, rng);
  EXPECT_EQ(cv::countNonZero(f.range), 0);
  EXPECT_GT(cv::countNonZero(f.intensity), 0);  // the amplitude image is still there
}

TEST(TofCamera, DepthEdgesMakeMixedPixels) {
  TofCameraConfig config = ideal_camera();
  config.mixed_pixel_probability = 1.0;
  const TofCamera camera(config);
  RayScene scene;
  scene.add(box_mesh(Vec3(-20, -20, 3.0), Vec3(20, 20, 4.0)), Material{0.5, 0.5, 1});
  scene.add(box_mesh(Vec3(0.0, -0.5, 1.0), Vec3(2.0, 0.5, 1.2)), Material{0.5, 0.5, 2});
  scene.commit();
  core::RandomSource rng(1);
  const io::Frame f = camera.render(scene, core::Pose{}, 0.0, rng);
  int between = 0;
  for (int v = 0; v < f.range.rows; ++v) {
    for (int u = 0; u < f.range.cols; ++u) {
      const float r = f.range.at<float>(v, u);
      if (r > 1.3f && r < 2.9f) {
        ++between;  // neither the box (~1 m) nor the wall (~3 m): a mixed pixel
      }
    }
  }
  EXPECT_GT(between, 100);  // the box covers the right half: its left edge, 144 rows
  EXPECT_LT(between, 400);  // only edges mix
}

TEST(TofCamera, RejectsBadConfiguration) {
  TofCameraConfig config;
  config.max_range_m = -1.0;
  EXPECT_THROW(TofCamera{config}, ConfigError);
  config = TofCameraConfig{};
  config.mixed_pixel_probability = 2.0;
  EXPECT_THROW(TofCamera{config}, ConfigError);
}

}  // namespace
}  // namespace ekfslam::sim
