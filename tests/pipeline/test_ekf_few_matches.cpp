// A step whose search finds fewer individually compatible matches than
// EkfSlamConfig::min_icms_for_update does not update the filter: no 3-point hypothesis can
// verify such matches, and after a VRO failure their search regions span the image.

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ekfslam::pipeline
