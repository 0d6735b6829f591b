// The pose NEES of eval/pose_nees.hpp: the NEES of a known error, a covariance that is not
// positive definite, and the ANEES bounds.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/eval/pose_nees.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::eval {
namespace {

using test::random_pose;
using test::random_pose_covariance;

TEST(PoseNees, AKnownErrorGivesItsMahalanobisDistance) {
  core::RandomSource rng(32);
  const core::Pose estimate = random_pose(rng);
  // Truth = estimate moved by 2 cm in x and 0.01 rad about its own z axis.
  const core::Pose truth{
      estimate.t + Vec3(0.02, 0.0, 0.0),
      core::quat_multiply(estimate.q, core::quat_from_rotation_vector(Vec3(0, 0, 0.01)))};
  const Vec6 e = core::minimal_pose_error(estimate, truth);
  EXPECT_NEAR(e[0], 0.02, 1e-12);
  EXPECT_NEAR(e[5], 0.01, 1e-9);
  const Mat7 P = random_pose_covariance(rng);
  const Mat6 sigma = core::minimal_pose_covariance(estimate.q, P);
  EXPECT_NEAR(pose_nees(estimate, P, truth), e.dot(sigma.fullPivLu().solve(e)), 1e-6);
  EXPECT_NEAR(pose_nees(estimate, P, estimate), 0.0, 1e-20);  // q̂* ⊗ q̂ rounds to ~1e-17
}

TEST(PoseNees, ANonPositiveDefiniteCovarianceIsInfinite) {
  core::RandomSource rng(33);
  const core::Pose estimate = random_pose(rng);
  EXPECT_EQ(pose_nees(estimate, Mat7::Zero(), random_pose(rng)),
            std::numeric_limits<double>::infinity());
}

TEST(PoseNees, AverageBoundsAreTheScaledChiSquareQuantiles) {
  // One χ²(2) draw: [χ²₂(0.025), χ²₂(0.975)] = [−2 ln 0.975, −2 ln 0.025].
  const auto [lower1, upper1] = average_chi_square_bounds(2.0, 1.0);
  EXPECT_NEAR(lower1, -2.0 * std::log(0.975), 1e-9);
  EXPECT_NEAR(upper1, -2.0 * std::log(0.025), 1e-9);
  // The average of 50 χ²(6) draws: the bounds of docs/consistency.md, around 6.
  const auto [lower, upper] = average_chi_square_bounds(6.0, 50.0);
  EXPECT_NEAR(lower, 5.078, 1e-3);
  EXPECT_NEAR(upper, 6.997, 1e-3);
}

}  // namespace
}  // namespace ekfslam::eval
