// predict, add_features, remove_features and normalize_quaternion against their dense
// textbook forms.

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "ekfslam/filter/feature_initialization.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::filter {
namespace {

using ekfslam::test::numerical_jacobian;

constexpr int kSamples = 5;

double max_abs_diff(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

bool exactly_symmetric(const MatX& P) {
  return P == P.transpose();
}

TEST(Predict, TouchesOnlyPoseRowsAndColumnsAndEqualsTheDenseForm) {
  core::RandomSource rng(201);
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 6);
    const core::Pose u{rng.normal_vec3(0.1),
                       core::quat_from_rotation_vector(rng.normal_vec3(0.05))};
    const Mat7 Q = test::random_covariance(rng, 7) * 1e-2;
    const EkfState before = state;

    ASSERT_TRUE(predict(state, u, Q));

    Mat7 F;
    Mat7 G;
    const core::Pose expected_pose = propagate_pose(before.T_world_cam(), u, &F, &G);
    const Eigen::Index n = before.dimension();
    MatX F_full = MatX::Identity(n, n);
    F_full.topLeftCorner<7, 7>() = F;
    MatX G_full = MatX::Zero(n, 7);
    G_full.topRows<7>() = G;
    const MatX expected_P =
        F_full * before.P * F_full.transpose() + G_full * Q * G_full.transpose();

    EXPECT_TRUE(state.x.head<7>().isApprox(to_vector(expected_pose), 1e-14));
    EXPECT_EQ(state.x.tail(n - 7), before.x.tail(n - 7));
    EXPECT_LT(max_abs_diff(state.P, expected_P), 1e-14);
    EXPECT_EQ(state.P.bottomRightCorner(n - 7, n - 7), before.P.bottomRightCorner(n - 7, n - 7));
    EXPECT_TRUE(exactly_symmetric(state.P));
  }
}

TEST(Predict, RejectsNonFiniteInputWithoutTouchingTheState) {
  core::RandomSource rng(202);
  EkfState state = test::random_state(rng, 2);
  const EkfState before = state;
  Mat7 Q = Mat7::Identity() * 1e-4;
  Q(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(predict(state, core::Pose{}, Q));
  core::Pose u;
  u.t.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(predict(state, u, Mat7::Identity()));
  EXPECT_EQ(state.x, before.x);
  EXPECT_EQ(state.P, before.P);
}

TEST(AddFeatures, CrossCovariancesEqualTheDenseJacobianFormula) {
  core::RandomSource rng(203);
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 3);
    std::vector<NewFeature> batch(3);
    for (std::size_t j = 0; j < batch.size(); ++j) {
      batch[j].p_cam = test::random_point_in_view(rng);
      batch[j].cov_pcam = test::random_covariance(rng, 3) * 0.1;
      batch[j].descriptor_ref = 40 + j;
    }
    const EkfState before = state;
    add_features(state, batch);

    // Dense: the augmented state g(x, p_1, p_2, p_3) = [x; r + R(q) p_j ...].
    const Eigen::Index n = before.dimension();
    const auto g = [&](const VecX& x_and_p) -> VecX {
      const VecX x = x_and_p.head(n);
      VecX out(n + 9);
      out.head(n) = x;
      for (Eigen::Index j = 0; j < 3; ++j) {
        out.segment<3>(n + 3 * j) =
            feature_from_camera_point(pose_of(x), x_and_p.segment<3>(n + 3 * j));
      }
      return out;
    };
    VecX x_and_p(n + 9);
    x_and_p << before.x, batch[0].p_cam, batch[1].p_cam, batch[2].p_cam;
    const MatX J = numerical_jacobian(g, x_and_p);
    MatX P_in = MatX::Zero(n + 9, n + 9);
    P_in.topLeftCorner(n, n) = before.P;
    for (Eigen::Index j = 0; j < 3; ++j) {
      P_in.block<3, 3>(n + 3 * j, n + 3 * j) = batch[static_cast<std::size_t>(j)].cov_pcam;
    }
    const MatX expected_P = J * P_in * J.transpose();

    ASSERT_EQ(state.feature_count(), 6u);
    EXPECT_TRUE(state.x.isApprox(g(x_and_p), 1e-14));
    EXPECT_LT(max_abs_diff(state.P, expected_P), 1e-8);
    EXPECT_EQ(state.P.topLeftCorner(n, n), before.P);
    EXPECT_TRUE(exactly_symmetric(state.P));
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(state.features[3 + j].id, before.next_feature_id + j);
      EXPECT_EQ(state.features[3 + j].descriptor_ref, 40 + j);
      EXPECT_EQ(state.features[3 + j].times_observed, 0);
    }
    EXPECT_EQ(state.next_feature_id, before.next_feature_id + 3);
  }
}

TEST(AddFeatures, OneByOneEqualsTheBatch) {
  core::RandomSource rng(204);
  EkfState a = test::random_state(rng, 2);
  EkfState b = a;
  std::vector<NewFeature> batch(4);
  for (NewFeature& nf : batch) {
    nf.p_cam = test::random_point_in_view(rng);
    nf.cov_pcam = Mat3::Identity() * 1e-3;
  }
  add_features(a, batch);
  for (const NewFeature& nf : batch) {
    const std::size_t index = add_feature(b, nf);
    EXPECT_EQ(index, b.feature_count() - 1);
  }
  EXPECT_TRUE(a.x.isApprox(b.x, 1e-15));
  EXPECT_LT(max_abs_diff(a.P, b.P), 1e-15);
}

TEST(AddFeatures, FromAnInitialStateGivesThePointCovariancePlusThePoseTerm) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  EkfState state = make_initial_state(core::Pose{}, Mat7::Zero());
  const camera::CameraPoint point = *camera::camera_point_from_pixel(camera, Vec2(60.0, 50.0), 3.0,
                                                                     camera::RangeType::radial, {});
  add_feature(state, NewFeature{point.p_cam, point.covariance, 7});
  EXPECT_TRUE(state.p_world_feature(0).isApprox(point.p_cam, 1e-15));
  EXPECT_LT(max_abs_diff(state.P.bottomRightCorner<3, 3>(), point.covariance), 1e-18);
  EXPECT_TRUE((state.P.topRightCorner<7, 3>().isZero(0.0)));
}

TEST(RemoveFeatures, CompactsStateCovarianceAndBookkeeping) {
  core::RandomSource rng(205);
  EkfState state = test::random_state(rng, 6);
  const EkfState before = state;
  const std::vector<std::size_t> remove = {4, 1, 4};
  remove_features(state, remove);

  const std::vector<std::size_t> kept = {0, 2, 3, 5};
  std::vector<Eigen::Index> rows = {0, 1, 2, 3, 4, 5, 6};
  for (const std::size_t i : kept) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      rows.push_back(feature_offset(i) + k);
    }
  }
  ASSERT_EQ(state.feature_count(), kept.size());
  ASSERT_EQ(state.dimension(), 7 + 3 * 4);
  for (std::size_t j = 0; j < kept.size(); ++j) {
    EXPECT_EQ(state.features[j].id, before.features[kept[j]].id);
    EXPECT_EQ(state.p_world_feature(j), before.p_world_feature(kept[j]));
  }
  for (std::size_t a = 0; a < rows.size(); ++a) {
    for (std::size_t b = 0; b < rows.size(); ++b) {
      ASSERT_EQ(state.P(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)),
                before.P(rows[a], rows[b]));
    }
  }
  EXPECT_EQ(state.next_feature_id, before.next_feature_id);

  remove_features(state, std::vector<std::size_t>{});  // no-op
  EXPECT_EQ(state.feature_count(), kept.size());
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  remove_features(state, all);
  EXPECT_EQ(state.feature_count(), 0u);
  EXPECT_TRUE(state.P == before.P.topLeftCorner(7, 7));
}

TEST(RemoveFeatures, OutOfRangeThrowsAndLeavesTheStateAlone) {
  core::RandomSource rng(206);
  EkfState state = test::random_state(rng, 3);
  const EkfState before = state;
  const std::vector<std::size_t> bad = {0, 3};
  EXPECT_THROW(remove_features(state, bad), std::invalid_argument);
  EXPECT_EQ(state.x, before.x);
  EXPECT_EQ(state.feature_count(), 3u);
}

TEST(NormalizeQuaternion, AppliesTheNormalizationJacobianToP) {
  core::RandomSource rng(207);
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_state(rng, 4);
    state.x.segment<4>(kQuatOffset) *= rng.uniform(0.8, 1.2);
    const EkfState before = state;
    normalize_quaternion(state);

    const auto g = [](const VecX& x) -> VecX {
      VecX out = x;
      out.segment<4>(kQuatOffset).normalize();
      return out;
    };
    const MatX J = numerical_jacobian(g, before.x);
    EXPECT_TRUE(state.x.isApprox(g(before.x), 1e-15));
    EXPECT_NEAR(state.x.segment<4>(kQuatOffset).norm(), 1.0, 1e-15);
    EXPECT_LT(max_abs_diff(state.P, J * before.P * J.transpose()), 1e-10);
    EXPECT_TRUE(exactly_symmetric(state.P));
    // The norm direction is gone from the q block.
    const Quat q = state.x.segment<4>(kQuatOffset);
    EXPECT_LT((state.P.block<4, 4>(kQuatOffset, kQuatOffset) * q).norm(), 1e-15);
  }
}

TEST(FeatureInfo, Bookkeeping) {
  FeatureInfo info;
  EXPECT_EQ(info.observed_ratio(), 1.0);
  EXPECT_EQ(info.mean_nis(), 0.0);
  for (int i = 0; i < 4; ++i) {
    info.record_predicted_visible();
  }
  info.record_inlier(1.0);
  info.record_inlier(3.0);
  EXPECT_EQ(info.times_observed, 2);
  EXPECT_EQ(info.steps_tracked, 2);
  EXPECT_DOUBLE_EQ(info.mean_nis(), 2.0);
  EXPECT_DOUBLE_EQ(info.last_nis, 3.0);
  EXPECT_DOUBLE_EQ(info.observed_ratio(), 0.5);
}

}  // namespace
}  // namespace ekfslam::filter
