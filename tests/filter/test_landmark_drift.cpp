// The keypoints' drift along a track (filter/landmark_drift.hpp): one step of drift spreads
// each feature's predicted pixel by σ_d² on both axes in the camera it is seen from, at any
// depth and camera pose; nothing else in the state changes; σ_d 0 and features behind the
// camera are left alone.

#include <gtest/gtest.h>

#include "ekfslam/filter/landmark_drift.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

/// The covariance of feature i's pixel in `camera` at the state's pose, from its own block
/// only (the pose taken as exact).
Mat2 pixel_covariance_of_feature(const EkfState& state, std::size_t i,
                                 const camera::PinholeCamera& camera) {
  const core::Pose T = state.T_world_cam();
  Mat23 J_pixel_point;
  EXPECT_TRUE(camera.project(core::inverse(T).transform(state.p_world_feature(i)), &J_pixel_point));
  const Mat23 J = J_pixel_point * T.rotation().transpose();  // ∂pixel/∂f
  const Eigen::Index c = feature_offset(i);
  return J * state.P.block<kFeatureSize, kFeatureSize>(c, c) * J.transpose();
}

TEST(LandmarkDrift, SpreadsEveryFeaturesPixelBySigmaSquaredOnBothAxes) {
  const camera::PinholeCamera camera = test::sr4000_camera(false);
  core::RandomSource rng(1701);
  for (int s = 0; s < 10; ++s) {
    const EkfState before = test::random_state(rng, 6);
    EkfState after = before;
    const double sigma = 0.3;
    add_landmark_drift(after, after.T_world_cam(), sigma, camera.intrinsics().fx,
                       camera.intrinsics().fy);
    for (std::size_t i = 0; i < before.feature_count(); ++i) {
      const Mat2 added = pixel_covariance_of_feature(after, i, camera) -
                         pixel_covariance_of_feature(before, i, camera);
      EXPECT_NEAR(added(0, 0), sigma * sigma, 1e-9);
      EXPECT_NEAR(added(1, 1), sigma * sigma, 1e-9);
      EXPECT_NEAR(added(0, 1), 0.0, 1e-9);
    }
    // Only the features' own 3×3 blocks change, and they stay symmetric.
    MatX changed = after.P - before.P;
    for (std::size_t i = 0; i < before.feature_count(); ++i) {
      changed.block<kFeatureSize, kFeatureSize>(feature_offset(i), feature_offset(i)).setZero();
    }
    EXPECT_EQ(changed.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((after.P - after.P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(after.x, before.x);
  }
}

TEST(LandmarkDrift, GrowsWithDepthAndLeavesZeroSigmaAndPointsBehindAlone) {
  core::RandomSource rng(1702);
  EkfState state = test::random_state(rng, 2);
  const core::Pose T = state.T_world_cam();
  state.x.segment<3>(feature_offset(0)) = T.transform(Vec3(0.0, 0.0, 4.0));
  state.x.segment<3>(feature_offset(1)) = T.transform(Vec3(0.0, 0.0, -1.0));  // behind
  const EkfState before = state;
  add_landmark_drift(state, T, 0.0, 200.0, 200.0);
  EXPECT_EQ(state.P, before.P);
  add_landmark_drift(state, T, 0.5, 200.0, 200.0);
  // 0.5 px at 4 m with f = 200 px: 1 cm on each axis across the ray, nothing along it.
  const Mat3 added_cam = T.rotation().transpose() *
                         (state.P - before.P).block<3, 3>(feature_offset(0), feature_offset(0)) *
                         T.rotation();
  EXPECT_NEAR(added_cam(0, 0), 1e-4, 1e-12);
  EXPECT_NEAR(added_cam(1, 1), 1e-4, 1e-12);
  EXPECT_NEAR(added_cam(2, 2), 0.0, 1e-12);
  const Eigen::Index behind = feature_offset(1);
  EXPECT_EQ((state.P - before.P).block(behind, behind, 3, 3).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace ekfslam::filter
