// Fault injection inside the filter (SPEC §8): a covariance that is not positive definite
// and NaN in the state or its inputs. Each operation either refuses and leaves the state as
// it was, or reports the fault; none throws, and check_covariance() names what is wrong.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/filter/consistency_monitor.hpp"
#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/individual_compatibility.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "ekfslam/sim/wall_scene.hpp"

namespace ekfslam::filter {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

const camera::PinholeCamera& test_camera() {
  static const camera::PinholeCamera camera(sim::sr4000_nominal_intrinsics());
  return camera;
}

const std::vector<Vec3> kPoints = {
    {0.1, 0.0, 2.0}, {-0.3, 0.2, 2.5}, {0.4, -0.2, 3.0}, {-0.2, -0.3, 2.2}, {0.3, 0.3, 2.8}};

/// A camera at the origin with kPoints in its map (σ 5 cm each), P healthy.
EkfState healthy_state() {
  Mat7 P_pose = Mat7::Zero();
  P_pose.diagonal() << 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5, 1e-5;
  EkfState state = make_initial_state(core::Pose{}, P_pose);
  std::vector<NewFeature> features;
  for (const Vec3& p : kPoints) {
    features.push_back({p, 0.0025 * Mat3::Identity(), features.size()});
  }
  add_features(state, features);
  return state;
}

/// One observation per feature, each at its predicted pixel moved by 2 px.
std::vector<Observation> observations_of(const EkfState& state) {
  std::vector<Observation> observations;
  for (std::size_t i = 0; i < state.feature_count(); ++i) {
    const auto predicted = predict_observation(healthy_state(), i, test_camera(), {});
    observations.push_back({i, predicted->pixel + Vec2(2.0, -2.0)});
  }
  return observations;
}

/// Equal entry by entry, NaN equal to NaN.
bool same(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
}

void expect_unchanged(const EkfState& state, const EkfState& before) {
  EXPECT_TRUE(same(state.x, before.x));
  EXPECT_TRUE(same(state.P, before.P));
  EXPECT_EQ(state.feature_count(), before.feature_count());
}

TEST(FilterFaults, PredictRefusesANanMotionOrCovariance) {
  EkfState state = healthy_state();
  const EkfState before = state;
  Mat7 Q = 1e-4 * Mat7::Identity();
  Q(3, 3) = kNan;
  EXPECT_FALSE(predict(state, core::Pose{}, Q));
  core::Pose T;
  T.t.x() = kNan;
  EXPECT_FALSE(predict(state, T, 1e-4 * Mat7::Identity()));
  expect_unchanged(state, before);
  EXPECT_TRUE(check_covariance(state).ok());
}

TEST(FilterFaults, AnIndefiniteCovarianceIsReportedAndNoUpdateUsesIt) {
  EkfState state = healthy_state();
  // A feature block flipped negative: P is finite and symmetric but not a covariance.
  state.P.block<3, 3>(feature_offset(2), feature_offset(2)) *= -1.0;
  EXPECT_EQ(check_covariance(state).issue, CovarianceIssue::not_positive_definite);
  const EkfState before = state;
  const std::vector<Observation> all = observations_of(state);
  const UpdateResult result = update(state, std::span(all).subspan(2, 1), test_camera(), {});
  EXPECT_EQ(result.status, UpdateStatus::innovation_not_positive_definite);
  expect_unchanged(state, before);
  // The search ellipse of that feature is not an ellipse: no ICM for it.
  frontend::FrameFeatures frame;
  frame.descriptors = frontend::Descriptors(frontend::DescriptorKind::float_l2, 4);
  frontend::Descriptors map(frontend::DescriptorKind::float_l2, 4);
  const std::vector<float> row = {1.0f, 2.0f, 3.0f, 4.0f};
  for (const Observation& o : all) {
    frontend::Keypoint kp;
    kp.pixel = o.pixel;
    frame.keypoints.push_back(kp);
    frame.descriptors.push_back_floats(row.data());
    map.push_back_floats(row.data());
  }
  const IndividualCompatibilityResult icm =
      find_individually_compatible_matches(state, map, frame, test_camera(), {}, {});
  for (const IndividuallyCompatibleMatch& m : icm.matches) {
    EXPECT_NE(m.feature, 2u);
  }
  EXPECT_FALSE(icm.matches.empty());  // the healthy features still match
}

TEST(FilterFaults, NanInTheStateIsReportedAndUpdatesRefuseIt) {
  for (const bool in_mean : {false, true}) {
    EkfState state = healthy_state();
    if (in_mean) {
      state.x[feature_offset(1)] = kNan;
    } else {
      state.P(feature_offset(1), 0) = state.P(0, feature_offset(1)) = kNan;
    }
    EXPECT_EQ(check_covariance(state).issue, CovarianceIssue::non_finite) << in_mean;
    const EkfState before = state;
    const std::vector<Observation> all = observations_of(state);
    EXPECT_FALSE(update(state, all, test_camera(), {}).ok()) << in_mean;
    expect_unchanged(state, before);
  }
}

TEST(FilterFaults, ANanNisFailsTheConsistencyTestInsteadOfPassingIt) {
  ConsistencyConfig config;
  const ConsistencyMonitor monitor(config);
  std::vector<FeatureInfo> inliers(4);
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    for (int step = 0; step < config.min_tracked_steps; ++step) {
      inliers[i].record_inlier(i < 2 ? kNan : 1.5);
    }
  }
  const ConsistencyResult result = monitor.test(inliers);
  EXPECT_TRUE(result.tested);
  EXPECT_EQ(result.stable, 4u);
  EXPECT_DOUBLE_EQ(result.pass_ratio, 0.5);
  EXPECT_FALSE(result.consistent);
}

}  // namespace
}  // namespace ekfslam::filter
