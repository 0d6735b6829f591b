// The range re-observation (filter/range_update.hpp): its Jacobians against numerical ones,
// the range and σ of a keypoint's point, the update against a textbook dense one, the gate,
// and a Monte-Carlo NEES of the update on draws from the prior.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ekfslam/filter/range_update.hpp"
#include "filter_fixtures.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::filter {
namespace {

using ekfslam::test::numerical_jacobian;

double max_abs_diff(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// The true range of feature i plus `error`, with σ `sigma`.
RangeObservation range_of(const EkfState& state, std::size_t i, double error, double sigma) {
  return {i, *observe_range(state.T_world_cam(), state.p_world_feature(i)) + error, sigma};
}

TEST(RangeModel, IsTheDistanceFromTheCameraCentre) {
  const core::Pose T{Vec3(1.0, -2.0, 0.5), core::quat_from_rotation_vector(Vec3(0.1, -0.4, 0.2))};
  const Vec3 p_cam(0.3, -0.4, 1.2);
  EXPECT_NEAR(*observe_range(T, T.transform(p_cam)), 1.3, 1e-12);
  EXPECT_FALSE(observe_range(T, T.t));  // at the camera centre
}

TEST(RangeModel, JacobiansMatchNumerical) {
  core::RandomSource rng(401);
  for (int s = 0; s < 20; ++s) {
    const core::Pose T = test::random_pose(rng);
    const Vec3 f = T.transform(test::random_point_in_view(rng));
    Mat17 J_pose;
    Mat13 J_feature;
    ASSERT_TRUE(observe_range(T, f, &J_pose, &J_feature));
    const auto of_pose = [&](const VecX& v) {
      return VecX::Constant(1, *observe_range(pose_from_vector(Vec7(v)), f));
    };
    const auto of_feature = [&](const VecX& v) {
      return VecX::Constant(1, *observe_range(T, Vec3(v)));
    };
    EXPECT_LT(max_abs_diff(J_pose, numerical_jacobian(of_pose, to_vector(T))), 1e-7);
    EXPECT_LT(max_abs_diff(J_feature, numerical_jacobian(of_feature, f)), 1e-7);
  }
}

TEST(RangeOfPoint, TakesTheNormAndTheSigmaAlongTheRay) {
  const Vec3 p(0.6, -0.8, 2.4);  // |p| = 2.6
  const Vec3 d = p / 2.6;
  // 2 cm along the ray, 5 mm across it.
  const Mat3 cov =
      0.02 * 0.02 * d * d.transpose() + 0.005 * 0.005 * (Mat3::Identity() - d * d.transpose());
  const std::optional<RangeObservation> r = range_of_point(7, p, cov);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->feature, 7u);
  EXPECT_NEAR(r->range_m, 2.6, 1e-12);
  EXPECT_NEAR(r->sigma_m, 0.02, 1e-12);
  EXPECT_FALSE(range_of_point(0, Vec3::Zero(), cov));
  EXPECT_FALSE(range_of_point(0, Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0), cov));
  EXPECT_FALSE(range_of_point(0, p, Mat3::Zero()));
}

/// The textbook update of the stacked ranges (R = diag σ²).
EkfState textbook_range_update(const EkfState& prior,
                               const std::vector<RangeObservation>& observations) {
  const Eigen::Index k = static_cast<Eigen::Index>(observations.size());
  MatX H = MatX::Zero(k, prior.dimension());
  VecX nu(k);
  VecX r(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const RangeObservation& obs = observations[static_cast<std::size_t>(j)];
    Mat17 H_pose;
    Mat13 H_feature;
    nu[j] = obs.range_m - *observe_range(prior.T_world_cam(), prior.p_world_feature(obs.feature),
                                         &H_pose, &H_feature);
    H.block<1, 7>(j, 0) = H_pose;
    H.block<1, 3>(j, feature_offset(obs.feature)) = H_feature;
    r[j] = obs.sigma_m * obs.sigma_m;
  }
  return test::textbook_update(prior, H, nu, r.asDiagonal());
}

TEST(RangeUpdate, EqualsTheTextbookDenseUpdate) {
  core::RandomSource rng(402);
  for (int s = 0; s < 5; ++s) {
    EkfState state = test::random_state(rng, 8);
    std::vector<RangeObservation> observations;
    for (const std::size_t i : {5u, 0u, 2u, 7u}) {
      observations.push_back(range_of(state, i, rng.normal(0.0, 0.02), 0.01 + 0.01 * i));
    }
    const EkfState expected = textbook_range_update(state, observations);
    const RangeUpdateResult result = range_update(state, observations, 0.999999);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.used, 4u);
    EXPECT_EQ(result.rejected, 0u);
    EXPECT_LT(max_abs_diff(state.x, expected.x), 1e-12);
    EXPECT_LT(max_abs_diff(state.P, expected.P), 1e-12);
    EXPECT_TRUE(state.P == state.P.transpose());
  }
}

TEST(RangeUpdate, TheGateLeavesOutARangeFarFromItsPrediction) {
  core::RandomSource rng(403);
  EkfState state = test::random_state(rng, 4);
  // Feature 1 is measured 2 m off: far outside its χ²₁(0.99) gate (S ~ (0.1 m)²).
  const std::vector<RangeObservation> all = {range_of(state, 0, 0.01, 0.02),
                                             range_of(state, 1, 2.0, 0.02),
                                             range_of(state, 3, -0.01, 0.02)};
  const std::vector<RangeObservation> kept = {all[0], all[2]};
  const EkfState expected = textbook_range_update(state, kept);
  const RangeUpdateResult result = range_update(state, all, 0.99);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.used, 2u);
  EXPECT_EQ(result.rejected, 1u);
  EXPECT_GT(result.nis_sum, 0.0);  // two NIS values, each inside the gate (6.63)
  EXPECT_LT(result.nis_sum, 2.0 * 6.635);
  EXPECT_LT(max_abs_diff(state.x, expected.x), 1e-12);

  EkfState unchanged = state;
  const std::vector<RangeObservation> outlier = {all[1]};
  const RangeUpdateResult none = range_update(unchanged, outlier, 0.99);
  EXPECT_TRUE(none.ok());
  EXPECT_EQ(none.used, 0u);
  EXPECT_EQ(none.nis_sum, 0.0);
  EXPECT_TRUE(unchanged.x == state.x && unchanged.P == state.P);
}

TEST(RangeUpdate, RejectsCallerBugs) {
  core::RandomSource rng(404);
  EkfState state = test::random_state(rng, 2);
  const std::vector<RangeObservation> bad_index = {{5, 2.0, 0.01}};
  EXPECT_THROW(range_update(state, bad_index, 0.99), std::invalid_argument);
  EXPECT_THROW(range_update(state, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(range_update(state, {}, 0.0), std::invalid_argument);
}

// Draw the truth from the prior, measure its ranges with the stated σ, update: the mean NEES
// of the updated position and features (15 dof; the orientation is held known) over the
// draws must match the dimension.
TEST(RangeUpdate, IsConsistentOnDrawsFromThePrior) {
  core::RandomSource rng(405);
  constexpr int kTrials = 400;
  constexpr std::size_t kFeatures = 4;
  EkfState prior = test::random_state(rng, kFeatures);
  // Orientation known (its block and correlations zero) so that the truth keeps a unit q.
  prior.P.middleRows<4>(kQuatOffset).setZero();
  prior.P.middleCols<4>(kQuatOffset).setZero();
  std::vector<Eigen::Index> kept = {0, 1, 2};
  for (std::size_t i = 0; i < kFeatures; ++i) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      kept.push_back(feature_offset(i) + c);
    }
  }
  const Eigen::Index d = static_cast<Eigen::Index>(kept.size());
  MatX P_kept(d, d);
  for (Eigen::Index a = 0; a < d; ++a) {
    for (Eigen::Index b = 0; b < d; ++b) {
      P_kept(a, b) = prior.P(kept[a], kept[b]);
    }
  }
  const MatX L = Eigen::LLT<MatX>(P_kept).matrixL();
  double nees_sum = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    VecX truth = prior.x;
    VecX w(d);
    for (Eigen::Index a = 0; a < d; ++a) {
      w[a] = rng.normal();
    }
    const VecX delta = L * w;
    for (Eigen::Index a = 0; a < d; ++a) {
      truth[kept[a]] += delta[a];
    }
    std::vector<RangeObservation> observations;
    for (std::size_t i = 0; i < kFeatures; ++i) {
      const double sigma = 0.01 + 0.005 * static_cast<double>(i);
      const double rho = *observe_range(pose_of(truth), feature_of(truth, i));
      observations.push_back({i, rho + rng.normal(0.0, sigma), sigma});
    }
    EkfState post = prior;
    ASSERT_TRUE(range_update(post, observations, 0.999999).ok());
    VecX e(d);
    MatX P_post(d, d);
    for (Eigen::Index a = 0; a < d; ++a) {
      e[a] = truth[kept[a]] - post.x[kept[a]];
      for (Eigen::Index b = 0; b < d; ++b) {
        P_post(a, b) = post.P(kept[a], kept[b]);
      }
    }
    nees_sum += e.dot(Eigen::LLT<MatX>(P_post).solve(e));
  }
  const double mean_nees = nees_sum / kTrials;
  // 15 dof; the mean of 400 χ²(15) has σ = √(30 / 400) ≈ 0.27.
  EXPECT_GT(mean_nees, 15.0 - 1.2);
  EXPECT_LT(mean_nees, 15.0 + 1.2);
}

}  // namespace
}  // namespace ekfslam::filter
