// The facade's Result from an estimator's step: the pose as a rigid transform and its
// covariance mapped from [r, q] to [δp_world, δθ_camera], against numerical Jacobians.

#include <gtest/gtest.h>

#include <stdexcept>

#include "ekfslam/api/result_from_step.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::api {
namespace {

// e(x) = [r − r̂; Log(R̂ᵀ R(q))] for x = [r; q] (q normalized): the documented coordinates.
Eigen::VectorXd documented_error(const Eigen::Isometry3d& T_hat, const Eigen::VectorXd& x) {
  const Quat q = x.segment<4>(3).normalized();
  const Eigen::AngleAxisd delta(T_hat.linear().transpose() * core::rotation_matrix(q));
  Eigen::VectorXd e(6);
  e << x.head<3>() - T_hat.translation(), delta.angle() * delta.axis();
  return e;
}

TEST(ResultFromStep, CovarianceIsThatOfThePositionInTheWorldAndTheRotationInTheCamera) {
  core::RandomSource rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    pipeline::StepResult step;
    step.T_world_cam = test::random_pose(rng);
    const Mat7 P = test::random_pose_covariance(rng);
    step.pose_covariance = P;
    const Result result = result_from_step(step);

    Eigen::VectorXd x(7);
    x << step.T_world_cam.t, step.T_world_cam.q;
    const Eigen::MatrixXd J = test::numerical_jacobian(
        [&](const Eigen::VectorXd& xi) { return documented_error(result.T_world_cam, xi); }, x);
    const Mat6 expected = J * P * J.transpose();
    EXPECT_LT((result.covariance - expected).norm(), 1e-6 * expected.norm()) << trial;
  }
}

TEST(ResultFromStep, PoseIsCameraToWorld) {
  core::RandomSource rng(12);
  pipeline::StepResult step;
  step.T_world_cam = test::random_pose(rng);
  step.pose_covariance = Mat7::Identity();
  const Result result = result_from_step(step);
  const Vec3 p_cam(0.3, -0.2, 1.5);
  EXPECT_LT((result.T_world_cam * p_cam - step.T_world_cam.transform(p_cam)).norm(), 1e-12);
  const core::Pose back = from_isometry(result.T_world_cam);
  EXPECT_LT((back.t - step.T_world_cam.t).norm(), 1e-12);
  EXPECT_LT(core::rotation_angle_between(back.q, step.T_world_cam.q), 1e-9);
}

TEST(ResultFromStep, CarriesTheConsistencyStatusAndTheOdometry) {
  pipeline::StepResult step;
  step.pose_covariance = Mat7::Identity();
  step.vro_failed = true;
  step.vro_status = "too_few_matches";
  step.inliers = 2;
  step.ms_per_stage = {{"features", 1.5}};
  pipeline::FilterDiagnostics diag;
  diag.tested = true;
  diag.stable_features = 9;
  diag.pass_ratio = 0.25;
  diag.reset = true;
  diag.reset_reason = "consistency";
  diag.map_size = 40;
  step.filter = diag;
  const Result result = result_from_step(step);
  EXPECT_TRUE(result.odometry_failed);
  EXPECT_FALSE(result.repeated_frame);
  EXPECT_EQ(result.odometry_status, "too_few_matches");
  EXPECT_EQ(result.inliers, 2u);
  EXPECT_EQ(result.map_size, 40u);
  EXPECT_TRUE(result.consistency.tested);
  EXPECT_EQ(result.consistency.stable_features, 9u);
  EXPECT_DOUBLE_EQ(result.consistency.pass_ratio, 0.25);
  EXPECT_TRUE(result.consistency.reset);
  EXPECT_EQ(result.consistency.reset_reason, ResetReason::consistency);
  ASSERT_EQ(result.ms_per_stage.size(), 1u);
  EXPECT_EQ(result.ms_per_stage[0].first, "features");
}

TEST(ResultFromStep, EveryResetReasonOfTheFilterHasItsValue) {
  EXPECT_EQ(parse_reset_reason(""), ResetReason::none);
  for (const ResetReason r :
       {ResetReason::consistency, ResetReason::vro_failure, ResetReason::odometry,
        ResetReason::covariance, ResetReason::non_finite}) {
    EXPECT_EQ(parse_reset_reason(to_string(r)), r) << to_string(r);
  }
  EXPECT_THROW((void)parse_reset_reason("gremlins"), std::logic_error);
}

TEST(ResultFromStep, AStepWithoutCovarianceIsABug) {
  EXPECT_THROW((void)result_from_step(pipeline::StepResult{}), std::logic_error);
}

}  // namespace
}  // namespace ekfslam::api
