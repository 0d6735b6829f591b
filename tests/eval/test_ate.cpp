#include <gtest/gtest.h>

#include <cmath>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/ate.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::deg;
using test::make_pose;
using test::stamped;

// Five poses, not collinear, centroid at the origin, with some rotation each.
io::Trajectory five_poses() {
  return {stamped(0.0, make_pose({1, 0, 0}, {0.1, 0, 0})),
          stamped(0.1, make_pose({-1, 0, 0}, {0, 0.2, 0})),
          stamped(0.2, make_pose({0, 2, 0}, {0, 0, 0.3})),
          stamped(0.3, make_pose({0, -2, 0}, {0.1, 0.1, 0})),
          stamped(0.4, make_pose({0, 0, 0}, {0, 0, 0}))};
}

const core::Pose kOffset = make_pose({0.5, -2.0, 1.5}, {deg(10), deg(-30), deg(60)});

TEST(Ate, ZeroAfterAlignmentOfARigidlyMovedCopy) {
  const io::Trajectory gt = five_poses();
  const io::Trajectory est = test::transformed(kOffset, gt);  // est world = kOffset ∘ gt world
  const AteResult ate = compute_ate(gt, est, associate(gt, est));
  EXPECT_FALSE(ate.alignment_degenerate);
  EXPECT_EQ(ate.stats.count, 5u);
  EXPECT_NEAR(ate.stats.rmse, 0.0, 1e-12);
  EXPECT_NEAR(ate.stats.max, 0.0, 1e-12);
  // The alignment undoes the offset: T_gt_est = kOffset⁻¹.
  const core::Pose expected = core::inverse(kOffset);
  EXPECT_LT((ate.T_gt_est.t - expected.t).norm(), 1e-12);
  EXPECT_LT(core::rotation_angle_between(ate.T_gt_est.q, expected.q), 1e-9);
}

TEST(Ate, KnownErrorsOfAScaledCopy) {
  // Scaling about the centroid by 1.1 leaves the identity as the best rigid alignment
  // (the cross-covariance is symmetric positive definite), so the errors are 0.1·|p|:
  // 0.1, 0.1, 0.2, 0.2, 0 — rmse √(0.1/5), mean 0.12, median 0.1, max 0.2.
  const io::Trajectory gt = five_poses();
  io::Trajectory est = gt;
  for (io::StampedPose& pose : est) {
    pose.T_world_cam.t *= 1.1;
  }
  est = test::transformed(kOffset, est);  // and seen from another frame: same errors
  const AteResult ate = compute_ate(gt, est, associate(gt, est));
  EXPECT_NEAR(ate.stats.rmse, std::sqrt(0.1 / 5.0), 1e-12);
  EXPECT_NEAR(ate.stats.mean, 0.12, 1e-12);
  EXPECT_NEAR(ate.stats.median, 0.1, 1e-12);
  EXPECT_NEAR(ate.stats.max, 0.2, 1e-12);
  ASSERT_EQ(ate.errors_m.size(), 5u);
  EXPECT_NEAR(ate.errors_m[2], 0.2, 1e-12);
  EXPECT_NEAR(ate.errors_m[4], 0.0, 1e-12);
}

TEST(Ate, UsesOnlyTheAssociatedPairs) {
  const io::Trajectory gt = five_poses();
  io::Trajectory est = gt;
  est[4].timestamp = 10.0;  // no partner: its (wrong) position must not count
  est[4].T_world_cam.t = Vec3(50, 50, 50);
  const auto pairs = associate(gt, est);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_NEAR(compute_ate(gt, est, pairs).stats.max, 0.0, 1e-12);
}

TEST(Ate, CollinearTrajectoryStillAligns) {
  io::Trajectory gt;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(stamped(0.1 * i, make_pose({1.0 * i, 0, 0})));
  }
  const io::Trajectory est = test::transformed(kOffset, gt);
  const AteResult ate = compute_ate(gt, est, associate(gt, est));
  EXPECT_TRUE(ate.alignment_degenerate);
  EXPECT_NEAR(ate.stats.max, 0.0, 1e-12);
}

TEST(Ate, StationaryEstimateHasTheSpreadOfTheGroundTruth) {
  io::Trajectory gt;
  io::Trajectory est;
  for (int i = 0; i < 3; ++i) {
    gt.push_back(stamped(0.1 * i, make_pose({1.0 * i, 0, 0})));
    est.push_back(stamped(0.1 * i, make_pose({4, 5, 6})));
  }
  // Best alignment puts the estimate on the ground truth's centroid (1, 0, 0).
  const AteResult ate = compute_ate(gt, est, associate(gt, est));
  EXPECT_TRUE(ate.alignment_degenerate);
  EXPECT_NEAR(ate.stats.mean, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(ate.stats.rmse, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(ate.stats.median, 1.0, 1e-12);
}

TEST(Ate, FewerThanThreePairsIsAnInputError) {
  const io::Trajectory gt = five_poses();
  io::Trajectory est(gt.begin(), gt.begin() + 2);
  EXPECT_THROW(compute_ate(gt, est, associate(gt, est)), InputError);
}

}  // namespace
}  // namespace ekfslam::eval
