#include <gtest/gtest.h>

#include <cmath>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/rpe.hpp"
#include "eval_fixtures.hpp"

namespace ekfslam::eval {
namespace {

using test::deg;
using test::make_pose;
using test::stamped;

// Poses at `stamps`, moving at `speed` [m/s] along the body x axis while turning at
// `yaw_rate` [rad/s] about z (at yaw_rate 0 a straight line along world x).
io::Trajectory constant_motion(const std::vector<double>& stamps, double speed, double yaw_rate) {
  io::Trajectory trajectory;
  for (const double t : stamps) {
    const double yaw = yaw_rate * t;
    const Vec3 p = yaw_rate == 0.0 ? Vec3(speed * t, 0, 0)
                                   : Vec3(speed / yaw_rate * std::sin(yaw),
                                          speed / yaw_rate * (1.0 - std::cos(yaw)), 0.0);
    trajectory.push_back(stamped(t, make_pose(p, {0, 0, yaw})));
  }
  return trajectory;
}

const std::vector<double> kHalfSeconds = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};

TEST(Rpe, ZeroForIdenticalTrajectoriesWithOneSegmentPerSecondAhead) {
  const io::Trajectory gt = constant_motion(kHalfSeconds, 1.0, deg(20));
  const RpeResult rpe = compute_rpe(gt, gt, associate(gt, gt));
  ASSERT_EQ(rpe.segments.size(), 5u);  // from 0, 0.5, 1, 1.5, 2 s; later ones lack t + 1 s
  EXPECT_EQ(rpe.segments[1].from, 1u);
  EXPECT_EQ(rpe.segments[1].to, 3u);
  EXPECT_DOUBLE_EQ(rpe.segments[1].dt_s, 1.0);
  EXPECT_NEAR(rpe.trans_m_per_s.max, 0.0, 1e-12);
  EXPECT_NEAR(rpe.rot_deg_per_s.max, 0.0, 1e-6);
}

TEST(Rpe, InvariantToARigidMoveOfTheEstimate) {
  const io::Trajectory gt = constant_motion(kHalfSeconds, 1.0, deg(20));
  const io::Trajectory est = test::transformed(make_pose({3, 2, 1}, {0.3, -0.2, 1.0}), gt);
  const RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  EXPECT_NEAR(rpe.trans_m_per_s.max, 0.0, 1e-12);
  EXPECT_NEAR(rpe.rot_deg_per_s.max, 0.0, 1e-6);
}

TEST(Rpe, KnownTranslationalDrift) {
  // The estimate travels 1.1 m per 1 m (straight, no turn): 0.1 m per second of error.
  const io::Trajectory gt = constant_motion(kHalfSeconds, 1.0, 0.0);
  const io::Trajectory est = constant_motion(kHalfSeconds, 1.1, 0.0);
  const RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  ASSERT_EQ(rpe.segments.size(), 5u);
  EXPECT_NEAR(rpe.trans_m_per_s.rmse, 0.1, 1e-12);
  EXPECT_NEAR(rpe.trans_m_per_s.mean, 0.1, 1e-12);
  EXPECT_NEAR(rpe.rot_deg_per_s.rmse, 0.0, 1e-9);
}

TEST(Rpe, KnownRotationalDrift) {
  // Both turn in place, the estimate 12 deg/s against the truth's 10 deg/s: 2 deg/s.
  const io::Trajectory gt = constant_motion(kHalfSeconds, 0.0, deg(10));
  const io::Trajectory est = constant_motion(kHalfSeconds, 0.0, deg(12));
  const RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  ASSERT_EQ(rpe.segments.size(), 5u);
  EXPECT_NEAR(rpe.rot_deg_per_s.rmse, 2.0, 1e-9);
  EXPECT_NEAR(rpe.rot_deg_per_s.mean, 2.0, 1e-9);
  EXPECT_NEAR(rpe.trans_m_per_s.rmse, 0.0, 1e-12);
}

TEST(Rpe, GainsMeasureHowMuchOfTheTrueMotionTheEstimateSees) {
  // Straight at 1 m/s without turning: the estimate covers 0.9 m per true metre.
  io::Trajectory gt = constant_motion(kHalfSeconds, 1.0, 0.0);
  io::Trajectory est = constant_motion(kHalfSeconds, 0.9, 0.0);
  RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  EXPECT_NEAR(rpe.trans_gain, 0.9, 1e-12);
  EXPECT_TRUE(std::isnan(rpe.rot_gain));  // no true rotation to compare with

  // Turning in place at 20 deg/s, the estimate at 16 deg/s: rotation gain 0.8.
  gt = constant_motion(kHalfSeconds, 0.0, deg(20));
  est = constant_motion(kHalfSeconds, 0.0, deg(16));
  rpe = compute_rpe(gt, est, associate(gt, est));
  EXPECT_NEAR(rpe.rot_gain, 0.8, 1e-9);
  EXPECT_TRUE(std::isnan(rpe.trans_gain));

  // The true motion itself: gains 1; a rigid move of the estimate changes nothing.
  gt = constant_motion(kHalfSeconds, 1.0, deg(20));
  est = test::transformed(make_pose({3, 2, 1}, {0.3, -0.2, 1.0}), gt);
  rpe = compute_rpe(gt, est, associate(gt, est));
  EXPECT_NEAR(rpe.rot_gain, 1.0, 1e-9);
  EXPECT_NEAR(rpe.trans_gain, 1.0, 1e-9);
}

TEST(Rpe, MixedErrorsGiveTheirRmseAndMean) {
  // Steps of 1 s; the estimate's step from 1 s to 2 s is 0.3 m too long, the others exact:
  // translational errors 0, 0.3, 0 m/s → mean 0.1, rmse √(0.09/3).
  const std::vector<double> stamps = {0, 1, 2, 3};
  const io::Trajectory gt = constant_motion(stamps, 1.0, 0.0);
  io::Trajectory est = gt;
  est[2].T_world_cam.t.x() += 0.3;
  est[3].T_world_cam.t.x() += 0.3;
  const RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  ASSERT_EQ(rpe.segments.size(), 3u);
  EXPECT_NEAR(rpe.segments[1].trans_m_per_s, 0.3, 1e-12);
  EXPECT_NEAR(rpe.trans_m_per_s.mean, 0.1, 1e-12);
  EXPECT_NEAR(rpe.trans_m_per_s.rmse, std::sqrt(0.09 / 3.0), 1e-12);
}

TEST(Rpe, DividesByTheActualDelta) {
  // Frames every 0.95 s (within the 0.1 s tolerance of 1 s): 0.095 m over 0.95 s = 0.1 m/s.
  const std::vector<double> stamps = {0.0, 0.95, 1.9, 2.85};
  const io::Trajectory gt = constant_motion(stamps, 1.0, 0.0);
  const io::Trajectory est = constant_motion(stamps, 1.1, 0.0);
  const RpeResult rpe = compute_rpe(gt, est, associate(gt, est));
  ASSERT_EQ(rpe.segments.size(), 3u);
  EXPECT_NEAR(rpe.segments[0].dt_s, 0.95, 1e-12);
  EXPECT_NEAR(rpe.trans_m_per_s.mean, 0.1, 1e-12);
}

TEST(Rpe, SkipsPairsWithoutAPartnerNearOneSecondLater) {
  // A gap from 1 s to 3 s: only 0→1 and 3→4 have a partner within 0.1 s of +1 s.
  const std::vector<double> stamps = {0.0, 0.5, 1.0, 3.0, 3.5, 4.0};
  const io::Trajectory gt = constant_motion(stamps, 1.0, 0.0);
  const RpeResult rpe = compute_rpe(gt, gt, associate(gt, gt));
  ASSERT_EQ(rpe.segments.size(), 2u);
  EXPECT_EQ(rpe.segments[0].from, 0u);
  EXPECT_EQ(rpe.segments[0].to, 2u);
  EXPECT_EQ(rpe.segments[1].from, 3u);
  EXPECT_EQ(rpe.segments[1].to, 5u);
}

TEST(Rpe, NoSegmentsWhenShorterThanTheDelta) {
  const io::Trajectory gt = constant_motion({0.0, 0.2, 0.4, 0.6}, 1.0, 0.0);
  const RpeResult rpe = compute_rpe(gt, gt, associate(gt, gt));
  EXPECT_TRUE(rpe.segments.empty());
  EXPECT_EQ(rpe.trans_m_per_s.count, 0u);
  EXPECT_TRUE(std::isnan(rpe.trans_m_per_s.rmse));
}

TEST(Rpe, RejectsBadOptionsAndTooFewPairs) {
  const io::Trajectory gt = constant_motion(kHalfSeconds, 1.0, 0.0);
  const auto pairs = associate(gt, gt);
  EXPECT_THROW(compute_rpe(gt, gt, pairs, {0.0, 0.0}), ConfigError);
  EXPECT_THROW(compute_rpe(gt, gt, pairs, {1.0, 1.0}), ConfigError);
  EXPECT_THROW(compute_rpe(gt, gt, pairs, {1.0, -0.1}), ConfigError);
  EXPECT_THROW(compute_rpe(gt, gt, {pairs.begin(), pairs.begin() + 2}), InputError);
}

}  // namespace
}  // namespace ekfslam::eval
