// A step whose search finds fewer individually compatible matches than
// EkfSlamConfig::min_icms_for_update, or whose in-filter RANSAC finds fewer low-innovation
// inliers than min_liis_for_update, does not update the filter: no 3-point hypothesis
// verifies such matches, and after a VRO failure their search regions span the image.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::pipeline {
namespace {

/// The first `n` keypoints of `features`, the first two moved by `shift_px`.
frontend::FrameFeatures first_keypoints(const frontend::FrameFeatures& features, std::size_t n,
                                        double shift_px) {
  frontend::FrameFeatures out = features;
  out.keypoints.resize(n);
  std::vector<bool> keep(features.keypoints.size(), false);
  for (std::size_t i = 0; i < n; ++i) {
    keep[i] = true;
  }
  out.descriptors.filter(keep);
  for (std::size_t i = 0; i < n && i < 2; ++i) {
    out.keypoints[i].pixel += Vec2(shift_px, -shift_px);
  }
  return out;
}

TEST(EkfWithFewMatches, AStepWithFewerIcmsThanTheMinimumDoesNotUpdate) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  core::RandomSource noise(11);
  // 40 keypoints: all of them become map features (the map takes up to 50).
  const frontend::FrameFeatures frame0 = first_keypoints(scene.observe(0, noise), 40, 0.0);
  // The next frame sees only two of them, 3 px off: VRO fails (too few matches), the filter
  // predicts no motion with the failure covariance and finds two ICMs.
  const frontend::FrameFeatures frame1 = first_keypoints(frame0, 2, 3.0);
  for (const std::size_t min_icms : {std::size_t{0}, std::size_t{3}}) {
    EkfSlamConfig config;
    config.min_icms_for_update = min_icms;
    config.min_liis_for_update = min_icms;  // 0: SPEC §4.E's literal reading
    EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
    const StepResult first = ekf.process_features(scene.timestamp(0), frame0, scene.camera());
    const StepResult second = ekf.process_features(scene.timestamp(1), frame1, scene.camera());
    ASSERT_TRUE(second.vro_failed);
    ASSERT_TRUE(second.filter.has_value());
    EXPECT_EQ(second.filter->icms, 2u) << min_icms;
    const double moved = (second.T_world_cam.t - first.T_world_cam.t).norm();
    if (min_icms == 3) {
      EXPECT_EQ(second.filter->liis + second.filter->hiis, 0u);
      EXPECT_EQ(moved, 0.0);  // the prediction: no motion
    } else {
      EXPECT_EQ(second.filter->hiis, 2u);  // accepted against the wide prior
      EXPECT_GT(moved, 1e-3);
    }
  }
}

TEST(EkfWithFewMatches, MatchesWithoutConsensusDoNotMoveThePose) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  core::RandomSource noise(12);
  const frontend::FrameFeatures frame0 = first_keypoints(scene.observe(0, noise), 40, 0.0);
  // The next frame sees six of them (too few for VRO), each moved its own way by 25 px: no
  // three of them agree on a pose that the others support.
  frontend::FrameFeatures frame1 = first_keypoints(frame0, 6, 0.0);
  const double angles[] = {0.0, 1.1, 2.3, 3.4, 4.4, 5.5};
  for (std::size_t i = 0; i < 6; ++i) {
    frame1.keypoints[i].pixel += 25.0 * Vec2(std::cos(angles[i]), std::sin(angles[i]));
  }
  for (const std::size_t min_liis : {std::size_t{0}, std::size_t{5}}) {
    EkfSlamConfig config;
    config.min_liis_for_update = min_liis;
    EkfSlamEstimator ekf({}, config, scene.true_pose(0), 5, /*with_reset=*/false);
    const StepResult first = ekf.process_features(scene.timestamp(0), frame0, scene.camera());
    const StepResult second = ekf.process_features(scene.timestamp(1), frame1, scene.camera());
    ASSERT_TRUE(second.vro_failed);
    ASSERT_TRUE(second.filter.has_value());
    EXPECT_EQ(second.filter->icms, 6u) << min_liis;
    const double moved = (second.T_world_cam.t - first.T_world_cam.t).norm();
    if (min_liis == 5) {
      EXPECT_EQ(second.filter->update, UpdateOutcome::no_consensus);
      EXPECT_EQ(second.filter->liis + second.filter->hiis, 0u);
      EXPECT_EQ(moved, 0.0);  // the prediction: no motion
    } else {
      EXPECT_EQ(second.filter->update, UpdateOutcome::updated);  // SPEC §4.D–E literally
      EXPECT_GT(second.filter->liis + second.filter->hiis, 0u);
      EXPECT_GT(moved, 1e-3);
    }
  }
}

}  // namespace
}  // namespace ekfslam::pipeline
