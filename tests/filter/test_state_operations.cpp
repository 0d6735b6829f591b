// predict, add_features, remove_features, normalize_quaternion and reanchor against their
// dense textbook forms.

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/feature_initialization.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/filter/reference_pose.hpp"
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

TEST(Reanchor, ExpressesTheMapInTheCameraFrameWithTheDenseJacobian) {
  core::RandomSource rng(208);
  for (int s = 0; s < kSamples; ++s) {
    for (const bool with_origin : {false, true}) {
      EkfState state =
          with_origin ? test::random_robocentric_state(rng, 5) : test::random_state(rng, 5);
      const EkfState before = state;
      const core::Pose T = reanchor(state);

      // Dense: x′ = g(x) = [identity pose; Rᵀ (f_i − r) ...; o ⊕ T], P′ = J P Jᵀ, J = ∂g/∂x.
      const Eigen::Index features_end = feature_offset(before.feature_count());
      const auto g = [&](const VecX& x) -> VecX {
        const core::Pose pose = pose_of(x);
        VecX out(x.size());
        out.head<7>() = to_vector(core::Pose{});
        for (Eigen::Index c = 7; c < features_end; c += 3) {
          out.segment<3>(c) = core::rotate_inverse(pose.q, x.segment<3>(c) - pose.t);
        }
        if (with_origin) {
          out.tail<7>() = to_vector(propagate_pose(pose_from_vector(x.tail<7>()), pose));
        }
        return out;
      };
      const MatX J = numerical_jacobian(g, before.x);
      EXPECT_EQ(to_vector(T), before.x.head<7>());
      EXPECT_TRUE(state.x.isApprox(g(before.x), 1e-14));
      EXPECT_LT(max_abs_diff(state.P, J * before.P * J.transpose()), 1e-8);
      EXPECT_TRUE(state.P.topRows<7>().isZero(0.0));
      EXPECT_TRUE(exactly_symmetric(state.P));
      EXPECT_EQ(state.has_origin, with_origin);
      ASSERT_EQ(state.feature_count(), before.feature_count());
      for (std::size_t i = 0; i < state.feature_count(); ++i) {
        EXPECT_EQ(state.features[i].id, before.features[i].id);
      }
    }
  }
}

TEST(Robocentric, CameraInReferenceComposesTheOriginWithTheDenseJacobian) {
  core::RandomSource rng(211);
  for (int s = 0; s < kSamples; ++s) {
    const EkfState state = test::random_robocentric_state(rng, 3);
    // Dense: g(x) = o ⊕ (r, q), its covariance J P Jᵀ with J = ∂g/∂x by central differences.
    const Eigen::Index o = state.origin_offset();
    const auto g = [o](const VecX& x) -> VecX {
      return to_vector(propagate_pose(pose_from_vector(x.segment<7>(o)), pose_of(x)));
    };
    const MatX J = numerical_jacobian(g, state.x);
    const PoseWithCovariance c = camera_in_reference(state);
    EXPECT_TRUE(to_vector(c.T).isApprox(g(state.x), 1e-14));
    EXPECT_LT(max_abs_diff(c.P, J * state.P * J.transpose()), 1e-8);
    EXPECT_TRUE(exactly_symmetric(c.P));
  }
  // A world-frame state: its pose and pose block.
  const EkfState world = test::random_state(rng, 2);
  const PoseWithCovariance c = camera_in_reference(world);
  EXPECT_EQ(to_vector(c.T), world.x.head<7>());
  EXPECT_EQ(Mat7(c.P), Mat7(world.P.topLeftCorner<7, 7>()));
}

TEST(Robocentric, PredictAddRemoveAndNormalizeKeepTheOriginBlockLast) {
  core::RandomSource rng(210);
  EkfState state = test::random_robocentric_state(rng, 3);
  const Vec7 origin = state.x.tail<7>();

  // predict: the origin's cross-covariance with the pose is F P_so, its own block untouched.
  const core::Pose u{rng.normal_vec3(0.1), core::quat_from_rotation_vector(rng.normal_vec3(0.05))};
  EkfState predicted = state;
  ASSERT_TRUE(predict(predicted, u, Mat7::Identity() * 1e-4));
  Mat7 F;
  static_cast<void>(propagate_pose(state.T_world_cam(), u, &F));
  const Eigen::Index o = state.origin_offset();
  EXPECT_LT((predicted.P.block<7, 7>(0, o) - F * state.P.block<7, 7>(0, o)).norm(), 1e-12);
  EXPECT_EQ(Mat7(predicted.P.block<7, 7>(o, o)), Mat7(state.P.block<7, 7>(o, o)));
  EXPECT_TRUE(exactly_symmetric(predicted.P));

  // add_features: the new features go before the origin; their cross-covariance with it is
  // J_pose P_so, everything else of the old P is kept.
  EkfState added = state;
  NewFeature nf;
  nf.p_cam = test::random_point_in_view(rng);
  nf.cov_pcam = Mat3::Identity() * 1e-4;
  const std::size_t index = add_feature(added, nf);
  ASSERT_EQ(added.dimension(), state.dimension() + 3);
  ASSERT_EQ(added.dimension(), added.expected_dimension());
  EXPECT_EQ(added.x.tail<7>(), origin);
  const Eigen::Index c = feature_offset(index);
  const Eigen::Index o2 = added.origin_offset();
  EXPECT_EQ(o2, o + 3);
  Mat37 J_pose;
  static_cast<void>(feature_from_camera_point(state.T_world_cam(), nf.p_cam, &J_pose));
  EXPECT_LT((added.P.block<3, 7>(c, o2) - J_pose * state.P.block<7, 7>(0, o)).norm(), 1e-12);
  EXPECT_EQ(Mat7(added.P.block<7, 7>(o2, o2)), Mat7(state.P.block<7, 7>(o, o)));
  EXPECT_EQ(added.P.topLeftCorner(o, o), state.P.topLeftCorner(o, o));
  EXPECT_EQ(added.P.block(0, o2, o, 7), state.P.block(0, o, o, 7));
  EXPECT_TRUE(exactly_symmetric(added.P));

  // remove_features: the origin block stays last with its values.
  EkfState removed = added;
  const std::vector<std::size_t> first{0};
  remove_features(removed, first);
  ASSERT_EQ(removed.dimension(), removed.expected_dimension());
  EXPECT_EQ(removed.x.tail<7>(), origin);
  EXPECT_EQ(Mat7(removed.P.bottomRightCorner<7, 7>()), Mat7(added.P.bottomRightCorner<7, 7>()));

  // normalize_quaternion: the origin's quaternion too.
  EkfState scaled = state;
  scaled.x.segment<4>(o + kQuatOffset) *= 1.1;
  normalize_quaternion(scaled);
  EXPECT_NEAR(scaled.x.segment<4>(o + kQuatOffset).norm(), 1.0, 1e-15);
  EXPECT_TRUE(scaled.origin().q.isApprox(state.origin().q, 1e-15));
}

TEST(Reanchor, KeepsEveryObservationPredictionAndItsCovariance) {
  // The camera sees the same points with the same uncertainty: only the frame changed.
  core::RandomSource rng(209);
  const camera::PinholeCamera camera = test::sr4000_camera();
  const UpdateConfig config;
  for (int s = 0; s < kSamples; ++s) {
    EkfState state = test::random_robocentric_state(rng, 4);
    const EkfState before = state;
    static_cast<void>(reanchor(state));
    for (std::size_t i = 0; i < state.feature_count(); ++i) {
      const std::optional<PredictedObservation> a = predict_observation(before, i, camera, config);
      const std::optional<PredictedObservation> b = predict_observation(state, i, camera, config);
      ASSERT_TRUE(a && b);
      EXPECT_LT((a->pixel - b->pixel).norm(), 1e-9);
      EXPECT_LT((a->S - b->S).norm(), 1e-9 * a->S.norm());
    }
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
