// ekf and ekf-fr measure their keypoints' pixel noise online (frontend/keypoint_noise.hpp,
// docs/method.md): on the feature-level simulation, whose keypoints carry a known σ, the
// filter's R converges to it; with the estimate off it stays the configured σ. The same for the
// range noise's scale over the point-noise model (frontend/range_noise.hpp), 1 where the
// simulation draws the model's noise. And the keypoints' drift along a track
// (frontend/keypoint_drift.hpp), none in the simulation, whose observations are independent.

#include <gtest/gtest.h>

#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::pipeline {
namespace {

/// The filter's diagnostics after 40 steps of the feature scene drawn with `scene_config`.
FilterDiagnostics after_run(const sim::FeatureSceneConfig& scene_config,
                            const EkfSlamConfig& config, std::uint64_t noise_seed) {
  const sim::FeatureScene scene{scene_config};
  EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
  core::RandomSource noise(noise_seed);
  FilterDiagnostics last;
  for (std::size_t k = 0; k < 40; ++k) {
    const StepResult step =
        ekf.process_features(scene.timestamp(k), scene.observe(k, noise), scene.camera());
    EXPECT_TRUE(step.filter.has_value());
    if (step.filter) {
      last = *step.filter;
    }
  }
  return last;
}

/// σ of R after 40 steps of the feature scene drawn with pixel σ `drawn_px`.
double sigma_after_run(double drawn_px, bool estimate) {
  sim::FeatureSceneConfig scene_config;
  scene_config.noise.pixel_sigma_px = drawn_px;
  EkfSlamConfig config;
  config.keypoint_noise.enabled = estimate;
  return after_run(scene_config, config, 17).pixel_sigma_px;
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
  EkfSlamConfig config;
  config.range_noise.enabled = estimate;
  return after_run({}, config, 23).range_sigma_scale;
}

TEST(EkfMeasuredRangeNoise, IsOneWhereTheKeypointsCarryTheModelsNoise) {
  const double scale = range_scale_after_run(true);
  EXPECT_NE(scale, 1.0) << "not measured";
  EXPECT_GT(scale, 0.9);
  EXPECT_LT(scale, 1.1);
  EXPECT_EQ(range_scale_after_run(false), 1.0);
}

/// The drift σ_d and R's σ after 40 steps of the feature scene (pixel σ 0.3, no drift),
/// starting from a configured σ_d of 0.5 px.
FilterDiagnostics drift_after_run(bool estimate) {
  sim::FeatureSceneConfig scene_config;
  scene_config.noise.pixel_sigma_px = 0.3;
  EkfSlamConfig config;
  config.landmark_drift_px = 0.5;
  config.keypoint_drift.enabled = estimate;
  return after_run(scene_config, config, 29);
}

TEST(EkfMeasuredDrift, FindsNoneWhereTheObservationsAreIndependent) {
  const FilterDiagnostics measured = drift_after_run(true);
  EXPECT_LT(measured.landmark_drift_px, 0.1);
  // R keeps the white part of the lag-1 residuals: the same σ as without drift.
  EXPECT_GT(measured.pixel_sigma_px, 0.27);
  EXPECT_LT(measured.pixel_sigma_px, 0.36);
  const FilterDiagnostics configured = drift_after_run(false);
  EXPECT_EQ(configured.landmark_drift_px, 0.5);
}

}  // namespace
}  // namespace ekfslam::pipeline
