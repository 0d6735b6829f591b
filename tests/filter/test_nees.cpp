// Monte-Carlo consistency: a static camera observing known landmarks. Every run draws the
// prior pose error, the landmark errors, the VRO pose-change error and the pixel noise from
// the covariances the filter is told; after predict and after update, the pose NEES averaged
// over the runs must lie inside its two-sided 95 % χ² bounds.
//
// The pose error is taken in minimal coordinates, e = [r − r̂; δθ] with
// q = q̂ ⊗ exp(δθ), and its covariance T P_ss Tᵀ, T = diag(I, 2 [L(q̂*)]_{1:3}) (6 dof;
// test::pose_nees in filter_fixtures.hpp).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/eval/pose_nees.hpp"
#include "ekfslam/filter/covariance_health.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/motion_model.hpp"
#include "ekfslam/filter/observation_model.hpp"
#include "ekfslam/filter/state_operations.hpp"
#include "filter_fixtures.hpp"

namespace ekfslam::filter {
namespace {

constexpr int kRuns = 200;
constexpr std::size_t kLandmarks = 20;
constexpr double kSigmaPosition = 0.02;  // m, prior pose
constexpr double kSigmaAngle = 0.01;     // rad, prior pose
constexpr double kSigmaLandmark = 0.01;  // m
constexpr double kSigmaDeltaPosition = 0.005;
constexpr double kSigmaDeltaAngle = 0.005;
constexpr double kSigmaPixel = 1.0;

using test::pose_covariance;
using test::pose_nees;

struct AverageNees {
  double predicted = 0.0;  ///< after predict
  double updated = 0.0;    ///< after update
};

/// kRuns seeded runs; the filter is told the true noise levels times `told_sigma_scale`.
AverageNees monte_carlo_pose_nees(double told_sigma_scale, std::uint64_t seed) {
  const camera::PinholeCamera camera = test::sr4000_camera();
  const core::Pose truth{Vec3(0.2, -0.1, 0.4),
                         core::quat_from_rotation_vector(Vec3(-0.5236, 0.1, 0.0))};
  core::RandomSource rng(seed);
  std::vector<Vec3> landmarks;
  for (std::size_t i = 0; i < kLandmarks; ++i) {
    landmarks.push_back(truth.transform(test::random_point_in_view(rng)));
  }
  const double told = told_sigma_scale;
  const UpdateConfig config{told * kSigmaPixel};

  AverageNees nees;
  for (int run = 0; run < kRuns; ++run) {
    // The prior at k−1: the truth (the camera does not move) plus an error drawn from P_0.
    core::Pose prior;
    prior.t = truth.t + rng.normal_vec3(kSigmaPosition);
    prior.q =
        core::quat_multiply(truth.q, core::quat_from_rotation_vector(rng.normal_vec3(kSigmaAngle)));
    EkfState state = make_initial_state(
        prior, pose_covariance(prior.q, told * kSigmaPosition, told * kSigmaAngle));
    // Known landmarks with independent errors.
    const Eigen::Index n = feature_offset(kLandmarks);
    state.x.conservativeResize(n);
    state.P.conservativeResize(n, n);
    state.P.rightCols(n - kPoseSize).setZero();
    state.P.bottomRows(n - kPoseSize).setZero();
    for (std::size_t i = 0; i < kLandmarks; ++i) {
      state.x.segment<3>(feature_offset(i)) = landmarks[i] + rng.normal_vec3(kSigmaLandmark);
      state.P.diagonal()
          .segment<3>(feature_offset(i))
          .setConstant(std::pow(told * kSigmaLandmark, 2));
      state.features.push_back(FeatureInfo{});
    }

    // VRO measures the zero motion with an error drawn from Q.
    core::Pose u;
    u.t = rng.normal_vec3(kSigmaDeltaPosition);
    u.q = core::quat_from_rotation_vector(rng.normal_vec3(kSigmaDeltaAngle));
    EXPECT_TRUE(predict(state, u,
                        pose_covariance(u.q, told * kSigmaDeltaPosition, told * kSigmaDeltaAngle)));
    nees.predicted += pose_nees(state, truth);

    std::vector<Observation> observations;
    for (std::size_t i = 0; i < kLandmarks; ++i) {
      const Vec2 z = *observe_feature(camera, truth, landmarks[i]);
      observations.push_back(
          {i, z + Vec2(rng.normal(0.0, kSigmaPixel), rng.normal(0.0, kSigmaPixel))});
    }
    EXPECT_TRUE(update(state, observations, camera, config).ok());
    EXPECT_TRUE(check_covariance(state).ok());
    nees.updated += pose_nees(state, truth);
  }
  nees.predicted /= kRuns;
  nees.updated /= kRuns;
  return nees;
}

/// Two-sided 95 % bounds of the average of kRuns χ²(6) draws.
std::pair<double, double> anees_bounds() {
  return eval::average_chi_square_bounds(6.0, kRuns);
}

TEST(Consistency, AveragePoseNeesOfAStaticCameraIsInsideItsChiSquareBounds) {
  const auto [lower, upper] = anees_bounds();
  const AverageNees nees = monte_carlo_pose_nees(1.0, 501);
  RecordProperty("anees_predicted", std::to_string(nees.predicted));
  RecordProperty("anees_updated", std::to_string(nees.updated));
  EXPECT_GT(nees.predicted, lower);
  EXPECT_LT(nees.predicted, upper);
  EXPECT_GT(nees.updated, lower);
  EXPECT_LT(nees.updated, upper);
}

TEST(Consistency, AnOverconfidentFilterFailsTheNeesTest) {
  const double upper = anees_bounds().second;
  const AverageNees nees = monte_carlo_pose_nees(0.5, 502);  // told half the true σ
  RecordProperty("anees_updated", std::to_string(nees.updated));
  EXPECT_GT(nees.predicted, upper);
  EXPECT_GT(nees.updated, upper);
}

}  // namespace
}  // namespace ekfslam::filter
