// ekf-fr's self-check against its odometry (pipeline/odometry_check.hpp): the VRO chain of
// a process, the distance of a pose from it, and the reset when the map pulls the pose away
// from what the odometry measures.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/pipeline/odometry_check.hpp"
#include "ekfslam/sim/feature_simulation.hpp"

namespace ekfslam::pipeline {
namespace {

Mat7 diagonal(double sigma_t, double sigma_q) {
  Mat7 P = Mat7::Zero();
  P.diagonal().head<3>().setConstant(sigma_t * sigma_t);
  P.diagonal().tail<4>().setConstant(sigma_q * sigma_q);
  return P;
}

TEST(OdometryChain, ComposesTheStepsFromItsStart) {
  OdometryChain chain;
  core::Pose start;
  start.t = Vec3(1.0, 2.0, 3.0);
  start.q = core::quat_from_rotation_vector(Vec3(0.0, 0.3, 0.0));
  chain.restart(start, diagonal(1e-3, 1e-3));
  core::Pose step;
  step.t = Vec3(0.1, 0.0, 0.2);
  step.q = core::quat_from_rotation_vector(Vec3(0.0, 0.05, 0.01));
  chain.advance(step, diagonal(0.01, 0.005));
  chain.advance(step, diagonal(0.01, 0.005));
  const core::Pose expected = core::compose(core::compose(start, step), step);
  EXPECT_LT((chain.pose().t - expected.t).norm(), 1e-12);
  EXPECT_LT(core::rotation_angle_between(chain.pose().q, expected.q), 1e-12);
  // Two steps of 1 cm σ: at least 2·(1 cm)² of position variance along each axis.
  EXPECT_GT(chain.covariance()(0, 0), 2e-4 - 1e-9);
}

TEST(OdometryChain, DistanceIsTheMahalanobisDistanceOverBothCovariances) {
  OdometryChain chain;
  chain.restart(core::Pose{}, diagonal(0.03, 1e-3));
  core::Pose filter_pose;
  EXPECT_NEAR(chain.squared_distance(filter_pose, diagonal(0.04, 1e-3)), 0.0, 1e-18);
  filter_pose.t = Vec3(0.1, 0.0, 0.0);
  // 0.1 m over σ² = 0.03² + 0.04² = 0.05²: d² = (0.1 / 0.05)² = 4.
  EXPECT_NEAR(chain.squared_distance(filter_pose, diagonal(0.04, 1e-3)), 4.0, 1e-9);
  // A singular joint covariance cannot be trusted.
  EXPECT_EQ(chain.squared_distance(filter_pose, Mat7::Zero() - diagonal(0.03, 1e-3)),
            std::numeric_limits<double>::infinity());
}

/// A camera that stands still while every keypoint's pixel creeps by `drift_px` per frame
/// to the right, its 3-D point unchanged: VRO (3-D to 3-D) measures no motion, the pixel
/// observations of the map a slow yaw. Returns the final estimated yaw error [rad] and the
/// number of resets with reason "odometry". `drift`: the keypoints' drift fixed at 0, or
/// measured online (frontend/keypoint_drift.hpp) per track or without the part neighbouring
/// tracks share.
enum class Drift { fixed, per_track, shared_removed };
std::pair<double, int> creeping_pixels(bool odometry_check, double drift_px,
                                       Drift drift = Drift::fixed) {
  const sim::FeatureScene scene{sim::FeatureSceneConfig{}};
  EkfSlamConfig config;
  config.odometry_check = odometry_check;
  config.consistency.min_tracked_steps = 10000;  // no NIS test: only the odometry check
  // The creep is a drift along every track, which the measured drift discounts: without it,
  // the map pulls as hard as it can.
  config.keypoint_drift.enabled = drift != Drift::fixed;
  config.keypoint_drift.remove_shared = drift == Drift::shared_removed;
  EkfSlamEstimator ekf({}, config, scene.true_pose(0), 3, /*with_reset=*/true);
  core::RandomSource noise(21);
  int odometry_resets = 0;
  StepResult step;
  for (int k = 0; k < 40; ++k) {
    frontend::FrameFeatures features = scene.observe(0, noise);
    for (frontend::Keypoint& kp : features.keypoints) {
      kp.pixel.x() += drift_px * k;
    }
    step = ekf.process_features(scene.timestamp(static_cast<std::size_t>(k)), features,
                                scene.camera());
    if (step.filter && step.filter->reset && step.filter->reset_reason == "odometry") {
      ++odometry_resets;
    }
  }
  return {core::rotation_angle_between(step.T_world_cam.q, scene.true_pose(0).q), odometry_resets};
}

TEST(EkfWithOdometryCheck, TheMapCannotPullThePoseAwayFromTheOdometry) {
  const auto [unchecked_error, unchecked_resets] = creeping_pixels(false, 0.5);
  const auto [checked_error, checked_resets] = creeping_pixels(true, 0.5);
  EXPECT_EQ(unchecked_resets, 0);
  EXPECT_GT(checked_resets, 0);
  // Without the check the filter follows the pixels: 40 frames · 0.5 px / fx ≈ 0.09 rad.
  EXPECT_GT(unchecked_error, 0.04);
  EXPECT_LT(checked_error, 0.5 * unchecked_error);
}

TEST(EkfWithMeasuredDrift, TheMapPullsLessWhenItsKeypointsCreep) {
  // The creep is 0.5 px per step along every track, and VRO's three-frame tracks measure
  // it (its lower confidence bound next to the scene's 1 px of white noise): the map's
  // features random-walk, so they pull the pose less (0.059 → 0.041 rad when written).
  const auto [fixed_error, fixed_resets] = creeping_pixels(false, 0.5);
  const auto [measured_error, measured_resets] = creeping_pixels(false, 0.5, Drift::per_track);
  EXPECT_EQ(measured_resets, 0);
  EXPECT_LT(measured_error, 0.8 * fixed_error);
  // Every keypoint creeps alike: the differences of neighbouring tracks (the default) read
  // that as no drift of the landmarks, so the map pulls as if fixed; here only the odometry
  // check (above) keeps the pose.
  const auto [shared_error, shared_resets] = creeping_pixels(false, 0.5, Drift::shared_removed);
  EXPECT_EQ(shared_resets, 0);
  EXPECT_GT(shared_error, 0.9 * fixed_error);
}

}  // namespace
}  // namespace ekfslam::pipeline
