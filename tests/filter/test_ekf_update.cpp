// The EKF update against a textbook dense implementation, the mean-only update, the
// per-feature prediction (search ellipse) and the failure values.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/observation_model.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

constexpr int kSamples = 5;

double max_abs_diff(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Dense H (2k × n) and ν from the analytic blocks (themselves checked numerically).
void dense_linearization(const EkfState& state, const std::vector<Observation>& observations,
                         const camera::PinholeCamera& camera, MatX& H, VecX& innovation) {
  const Eigen::Index k2 = 2 * static_cast<Eigen::Index>(observations.size());
  H = MatX::Zero(k2, state.dimension());
  innovation.resize(k2);
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const Eigen::Index row = 2 * static_cast<Eigen::Index>(j);
    const Observation& obs = observations[j];
    Mat27 H_pose;
    Mat23 H_feature;
    const Vec2 h = *observe_feature(camera, state.T_world_cam(), state.p_world_feature(obs.feature),
                                    &H_pose, &H_feature);
    H.block<2, 7>(row, 0) = H_pose;
    H.block<2, 3>(row, feature_offset(obs.feature)) = H_feature;
    innovation.segment<2>(row) = obs.pixel - h;
  }
}

/// The textbook update of the stacked pixel observations.
EkfState textbook_update(const EkfState& prior, const std::vector<Observation>& observations,
                         const camera::PinholeCamera& camera, double sigma_px) {
  MatX H;
  VecX nu;
  dense_linearization(prior, observations, camera, H, nu);
  return test::textbook_update(prior, H, nu,
                               sigma_px * sigma_px * MatX::Identity(H.rows(), H.rows()));
}

/// Observations of the given features: their predicted pixels plus a few pixels of noise.
std::vector<Observation> noisy_observations(const EkfState& state,
                                            const std::vector<std::size_t>& features,
                                            const camera::PinholeCamera& camera,
                                            core::RandomSource& rng) {
  std::vector<Observation> observations;
  for (const std::size_t i : features) {
    const Vec2 h = *observe_feature(camera, state.T_world_cam(), state.p_world_feature(i));
    observations.push_back({i, h + Vec2(rng.normal(0.0, 3.0), rng.normal(0.0, 3.0))});
  }
  return observations;
}

class EkfUpdateTest : public ::testing::Test {
 protected:
  camera::PinholeCamera camera_ = test::sr4000_camera();
  UpdateConfig config_;
};

TEST_F(EkfUpdateTest, EqualsTheTextbookDenseUpdate) {
  core::RandomSource rng(301);
  config_.pixel_sigma_px = 1.3;
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 8);
    const std::vector<Observation> observations =
        noisy_observations(state, {6, 1, 3, 0, 7}, camera_, rng);
    const EkfState expected = textbook_update(state, observations, camera_, 1.3);

    ASSERT_TRUE(update(state, observations, camera_, config_).ok());
    EXPECT_LT(max_abs_diff(state.x, expected.x), 1e-12);
    EXPECT_LT(max_abs_diff(state.P, expected.P), 1e-12);
    EXPECT_TRUE(state.P == state.P.transpose());
    EXPECT_NEAR(state.x.segment<4>(kQuatOffset).norm(), 1.0, 1e-15);
  }
}

TEST_F(EkfUpdateTest, KeepsPSymmetricPositiveDefiniteAndShrinksIt) {
  core::RandomSource rng(302);
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 10);
    const MatX P_prior = state.P;
    const std::vector<Observation> observations =
        noisy_observations(state, {0, 2, 4, 5, 9}, camera_, rng);
    ASSERT_TRUE(update(state, observations, camera_, config_).ok());
    const CovarianceHealth health = check_covariance(state);
    EXPECT_TRUE(health.ok());
    EXPECT_FALSE(health.symmetrized);  // already exactly symmetric
    // The prior minus the posterior (before renormalization: compare on the feature block,
    // which renormalization leaves alone) is positive semi-definite.
    const Eigen::Index n = state.dimension();
    const MatX shrink =
        P_prior.bottomRightCorner(n - 7, n - 7) - state.P.bottomRightCorner(n - 7, n - 7);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(shrink).eigenvalues().minCoeff(), -1e-12);
  }
}

TEST_F(EkfUpdateTest, MeanUpdateEqualsTheFullUpdatesMean) {
  core::RandomSource rng(303);
  VecX x_hat;  // reused across calls
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 7);
    const std::vector<Observation> three = noisy_observations(state, {5, 0, 2}, camera_, rng);
    const MatX P_before = state.P;
    ASSERT_TRUE(mean_update(state, three, camera_, config_, x_hat).ok());
    ASSERT_TRUE(update(state, three, camera_, config_).ok());
    EXPECT_LT(max_abs_diff(x_hat, state.x), 1e-12);
    EXPECT_NE(P_before, state.P);
  }
}

TEST_F(EkfUpdateTest, PredictedObservationIsTheDenseInnovationCovariance) {
  core::RandomSource rng(304);
  config_.pixel_sigma_px = 0.7;
  for (int s = 0; s < kSamples; ++s) {
    const EkfState state = test::random_state(rng, 6);
    for (std::size_t i = 0; i < state.feature_count(); ++i) {
      MatX H;
      VecX nu;
      dense_linearization(state, {Observation{i, Vec2::Zero()}}, camera_, H, nu);
      const MatX S = H * state.P * H.transpose() + 0.49 * MatX::Identity(2, 2);
      const std::optional<PredictedObservation> prediction =
          predict_observation(state, i, camera_, config_);
      ASSERT_TRUE(prediction.has_value());
      EXPECT_TRUE(prediction->pixel.isApprox(-nu, 1e-14));
      EXPECT_LT(max_abs_diff(prediction->S, S), 1e-9 * S.norm());
      EXPECT_EQ(prediction->S(0, 1), prediction->S(1, 0));
    }
  }
}

TEST(NormalizedInnovationSquared, IsTheMahalanobisDistance) {
  Mat2 S;
  S << 4.0, 1.0, 1.0, 2.0;
  const Vec2 nu(1.0, -2.0);
  EXPECT_NEAR(normalized_innovation_squared(nu, S), nu.dot(S.ldlt().solve(nu)), 1e-14);
  EXPECT_TRUE(std::isinf(normalized_innovation_squared(nu, -S)));
}

TEST_F(EkfUpdateTest, EmptyObservationsAreANoOp) {
  core::RandomSource rng(305);
  EkfState state = test::random_state(rng, 3);
  const EkfState before = state;
  EXPECT_TRUE(update(state, {}, camera_, config_).ok());
  EXPECT_EQ(state.x, before.x);
  EXPECT_EQ(state.P, before.P);
}

TEST_F(EkfUpdateTest, UnprojectableFeatureIsReportedAndNothingChanges) {
  core::RandomSource rng(306);
  EkfState state = test::random_state(rng, 4);
  std::vector<Observation> observations = noisy_observations(state, {0, 1, 3}, camera_, rng);
  state.x.segment<3>(feature_offset(1)) = state.T_world_cam().transform(Vec3(0.1, 0.0, -2.0));
  const EkfState before = state;
  const UpdateResult result = update(state, observations, camera_, config_);
  EXPECT_EQ(result.status, UpdateStatus::not_projectable);
  EXPECT_EQ(result.observation, 1u);
  EXPECT_EQ(state.x, before.x);
  EXPECT_EQ(state.P, before.P);
  VecX x_hat;
  EXPECT_EQ(mean_update(state, observations, camera_, config_, x_hat).status,
            UpdateStatus::not_projectable);
  EXPECT_FALSE(predict_observation(state, 1, camera_, config_).has_value());
}

TEST_F(EkfUpdateTest, InnovationCovarianceNotPositiveDefiniteIsReported) {
  core::RandomSource rng(307);
  EkfState state = test::random_state(rng, 4);
  const std::vector<Observation> observations = noisy_observations(state, {2, 3}, camera_, rng);
  state.P.block<3, 3>(feature_offset(2), feature_offset(2)) = -10.0 * Mat3::Identity();
  const EkfState before = state;
  EXPECT_EQ(update(state, observations, camera_, config_).status,
            UpdateStatus::innovation_not_positive_definite);
  EXPECT_EQ(state.x, before.x);
  EXPECT_EQ(state.P, before.P);

  state.P(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(update(state, observations, camera_, config_).status,
            UpdateStatus::innovation_not_positive_definite);
}

TEST_F(EkfUpdateTest, NonFiniteResultIsReportedAndNothingChanges) {
  core::RandomSource rng(308);
  EkfState state = test::random_state(rng, 4);
  const std::vector<Observation> observations = noisy_observations(state, {0, 1}, camera_, rng);
  const Eigen::Index c = feature_offset(3);  // an unobserved feature's cross-covariance
  state.P(c, 0) = state.P(0, c) = std::numeric_limits<double>::quiet_NaN();
  const VecX x_before = state.x;
  EXPECT_EQ(update(state, observations, camera_, config_).status, UpdateStatus::non_finite);
  EXPECT_EQ(state.x, x_before);
  VecX x_hat;
  EXPECT_EQ(mean_update(state, observations, camera_, config_, x_hat).status,
            UpdateStatus::non_finite);
}

TEST_F(EkfUpdateTest, FeatureIndexOutOfRangeThrows) {
  core::RandomSource rng(309);
  EkfState state = test::random_state(rng, 2);
  const std::vector<Observation> observations = {{2, Vec2(10.0, 10.0)}};
  EXPECT_THROW(update(state, observations, camera_, config_), std::invalid_argument);
  EXPECT_THROW(predict_observation(state, 2, camera_, config_), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::filter
