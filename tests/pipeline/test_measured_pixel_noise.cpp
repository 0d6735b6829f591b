// ekf and ekf-fr measure their keypoints' pixel noise online (frontend/keypoint_noise.hpp,
// docs/method.md): on the feature-level simulation, whose keypoints carry a known σ, the
// filter's R converges to it; with the estimate off it stays the configured σ. The same for the
// range noise's scale over the point-noise model (frontend/range_noise.hpp), 1 where the
// simulation draws the model's noise.

#include <gtest/gtest.h>

#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::pipeline {
namespace {

/// σ of R after 40 steps of the feature scene drawn with pixel σ `drawn_px`.
double sigma_after_run(double drawn_px, bool estimate) {
  sim::FeatureSceneConfig scene_config;
  scene_config.noise.pixel_sigma_px = drawn_px;
  const sim::FeatureScene scene{scene_config};
  EkfSlamConfig config;
  config.keypoint_noise.enabled = estimate;
  EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
  core::RandomSource noise(17);
  double sigma = 0.0;
  for (std::size_t k = 0; k < 40; ++k) {
    const StepResult step =
        ekf.process_features(scene.timestamp(k), scene.observe(k, noise), scene.camera());
    EXPECT_TRUE(step.filter.has_value());
    sigma = step.filter->pixel_sigma_px;
  }
  return sigma;
}

TEST(EkfMeasuredPixelNoise, ConvergesToTheKeypointsNoise) {
  for (const double drawn : {0.3, 2.0}) {
    // The range noise of the 3-D points and the fit's error add a little (conservative).
    const double sigma = sigma_after_run(drawn, true);
    EXPECT_GT(sigma, 0.95 * drawn) << "drawn " << drawn;
    EXPECT_LT(sigma, 1.2 * drawn) << "drawn " << drawn;
  }
}

TEST(EkfMeasuredPixelNoise, OffKeepsTheConfiguredSigma) {
  EXPECT_EQ(sigma_after_run(0.3, false), 1.0);
}

/// The range noise's scale after 40 steps of the feature scene, whose keypoints carry the
/// point-noise model's range σ (× 1).
double range_scale_after_run(bool estimate) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  EkfSlamConfig config;
  config.range_noise.enabled = estimate;
  EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
  core::RandomSource noise(23);
  double scale = 0.0;
  for (std::size_t k = 0; k < 40; ++k) {
    const StepResult step =
        ekf.process_features(scene.timestamp(k), scene.observe(k, noise), scene.camera());
    EXPECT_TRUE(step.filter.has_value());
    scale = step.filter->range_sigma_scale;
  }
  return scale;
}

TEST(EkfMeasuredRangeNoise, IsOneWhereTheKeypointsCarryTheModelsNoise) {
  const double scale = range_scale_after_run(true);
  EXPECT_NE(scale, 1.0) << "not measured";
  EXPECT_GT(scale, 0.9);
  EXPECT_LT(scale, 1.1);
  EXPECT_EQ(range_scale_after_run(false), 1.0);
}

}  // namespace
}  // namespace ekfslam::pipeline
