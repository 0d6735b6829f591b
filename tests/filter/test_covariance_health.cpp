// check_covariance(): finite, symmetric (small asymmetry repaired), positive definite apart
// from the quaternion's norm direction.

#include <gtest/gtest.h>

#include <limits>

#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

TEST(CovarianceHealth, HealthyStatesPass) {
  core::RandomSource rng(401);
  EkfState state = test::random_state(rng, 5);
  EXPECT_TRUE(check_covariance(state).ok());
  normalize_quaternion(state);  // P is now singular along q̂ in its q block
  const CovarianceHealth health = check_covariance(state);
  EXPECT_TRUE(health.ok());
  EXPECT_EQ(health.asymmetry, 0.0);
  EXPECT_FALSE(health.symmetrized);

  EkfState initial = make_initial_state(core::Pose{}, Mat7::Identity() * 1e-6);
  EXPECT_TRUE(check_covariance(initial).ok());
}

TEST(CovarianceHealth, SmallAsymmetryIsRepaired) {
  core::RandomSource rng(402);
  EkfState state = test::random_state(rng, 4);
  state.P(3, 12) += 1e-10;
  const CovarianceHealth health = check_covariance(state);
  EXPECT_TRUE(health.ok());
  EXPECT_TRUE(health.symmetrized);
  EXPECT_GT(health.asymmetry, 0.0);
  EXPECT_TRUE(state.P == state.P.transpose());
}

TEST(CovarianceHealth, LargeAsymmetryIsReportedNotRepaired) {
  core::RandomSource rng(403);
  EkfState state = test::random_state(rng, 4);
  state.P(3, 12) += 1e-2;
  const MatX P = state.P;
  const CovarianceHealth health = check_covariance(state);
  EXPECT_EQ(health.issue, CovarianceIssue::asymmetric);
  EXPECT_FALSE(health.symmetrized);
  EXPECT_EQ(state.P, P);
}

TEST(CovarianceHealth, NonFiniteIndefiniteAndMisSizedAreReported) {
  core::RandomSource rng(404);
  const EkfState good = test::random_state(rng, 4);

  EkfState nan = good;
  nan.P(8, 8) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_covariance(nan).issue, CovarianceIssue::non_finite);

  EkfState indefinite = good;
  indefinite.P.block<3, 3>(feature_offset(2), feature_offset(2)) *= -1.0;
  EXPECT_EQ(check_covariance(indefinite).issue, CovarianceIssue::not_positive_definite);

  EkfState singular = good;  // a second null direction besides q̂
  normalize_quaternion(singular);
  singular.P.row(0).setZero();
  singular.P.col(0).setZero();
  EXPECT_EQ(check_covariance(singular).issue, CovarianceIssue::not_positive_definite);

  EkfState missized = good;
  missized.features.pop_back();
  EXPECT_EQ(check_covariance(missized).issue, CovarianceIssue::wrong_size);
}

}  // namespace
}  // namespace ekfslam::filter
