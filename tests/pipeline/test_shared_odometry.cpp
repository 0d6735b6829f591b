// The inflation of VRO's covariance for the information it shares with the map
// (pipeline/shared_odometry.hpp): n / max(n − m, 3).
#include "ekfslam/pipeline/shared_odometry.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::pipeline {
namespace {

std::vector<frontend::Match> matches_from(std::size_t first, std::size_t count) {
  std::vector<frontend::Match> matches;
  for (std::size_t i = 0; i < count; ++i) {
    matches.push_back({first + i, i, 0.0});
  }
  return matches;
}

TEST(SharedOdometry, NoInlierInTheMapLeavesTheCovariance) {
  const std::vector<bool> in_map(40, false);
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(0, 30), in_map), 1.0);
  EXPECT_DOUBLE_EQ(shared_odometry_inflation({}, in_map), 1.0);
}

TEST(SharedOdometry, ScalesByAllInliersOverTheIndependentOnes) {
  std::vector<bool> in_map(40, false);
  for (std::size_t k = 0; k < 20; ++k) {
    in_map[k] = true;  // keypoints 0-19 of frame k-1 were used by the map
  }
  // Inliers 10..39: 10 shared (10-19), 20 independent.
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(10, 30), in_map), 30.0 / 20.0);
  // Inliers 0..24: 20 shared, 5 independent.
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(0, 25), in_map), 25.0 / 5.0);
}

TEST(SharedOdometry, AtMostAllInliersOverTheMinimalSample) {
  const std::vector<bool> in_map(40, true);
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(0, 30), in_map),
                   30.0 / static_cast<double>(kMinIndependentInliers));
  // Fewer inliers than the minimal sample: never below 1.
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(0, 2), in_map), 1.0);
}

TEST(SharedOdometry, KeypointsBeyondTheMaskAreNotInTheMap) {
  const std::vector<bool> in_map(5, true);  // a mask of another, smaller frame
  // Inliers 0..9: 5 shared, 5 independent.
  EXPECT_DOUBLE_EQ(shared_odometry_inflation(matches_from(0, 10), in_map), 2.0);
}

/// The final position error and each step's inflation over 40 steps of the feature scene.
struct SceneRun {
  double final_error_m = 0.0;
  std::vector<double> inflation;
  std::vector<std::size_t> vro_inliers;
};

SceneRun run_feature_scene(SharedOdometry shared) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  EkfSlamConfig config;
  config.shared_odometry = shared;
  EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
  core::RandomSource noise(17);
  SceneRun run;
  for (std::size_t k = 0; k < 40; ++k) {
    const StepResult step =
        ekf.process_features(scene.timestamp(k), scene.observe(k, noise), scene.camera());
    run.inflation.push_back(step.filter->odometry_inflation);
    run.vro_inliers.push_back(step.inliers);
    run.final_error_m = (step.T_world_cam.t - scene.true_pose(k).t).norm();
  }
  return run;
}

TEST(SharedOdometry, TheFilterInflatesOnceItsMapSharesVrosKeypoints) {
  const SceneRun ignored = run_feature_scene(SharedOdometry::ignore);
  const SceneRun inflated = run_feature_scene(SharedOdometry::inflate);
  for (std::size_t k = 0; k < ignored.inflation.size(); ++k) {
    EXPECT_EQ(ignored.inflation[k], 1.0) << "step " << k;
  }
  // From the second VRO step on, the map's points are among VRO's inliers (the first map is
  // all of frame 0's keypoints); never more than all inliers over the minimal sample.
  for (std::size_t k = 1; k < inflated.inflation.size(); ++k) {
    EXPECT_GT(inflated.inflation[k], 1.0) << "step " << k;
    EXPECT_LE(inflated.inflation[k], static_cast<double>(inflated.vro_inliers[k]) /
                                         static_cast<double>(kMinIndependentInliers))
        << "step " << k;
  }
  // Both track the scene (its 40 steps move the camera about 2 m).
  EXPECT_LT(ignored.final_error_m, 0.1);
  EXPECT_LT(inflated.final_error_m, 0.1);
}

}  // namespace
}  // namespace ekfslam::pipeline
