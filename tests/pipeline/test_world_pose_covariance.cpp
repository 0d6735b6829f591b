// The world-frame pose covariance across filter processes (pipeline/world_pose_covariance.hpp)
// against the numerical Jacobian of the composed pose, and the dead-reckoning covariance.

#include "ekfslam/pipeline/world_pose_covariance.hpp"

#include <gtest/gtest.h>

#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::pipeline {
namespace {

/// T ⊕ (δr, δθ) = (t + δr, q ⊗ exp(δθ)): the perturbation minimal coordinates describe.
core::Pose perturbed(const core::Pose& T, const Eigen::VectorXd& delta) {
  return {T.t + delta.head<3>(),
          core::quat_multiply(T.q, core::quat_from_rotation_vector(delta.tail<3>()))};
}

/// The 7×7 covariance over [r, q] of T ⊕ δ for δ ~ N(0, Σ) (first order).
Mat7 covariance_over_r_q(const Quat& q, const Mat6& sigma) {
  Eigen::Matrix<double, 7, 6> J = Eigen::Matrix<double, 7, 6>::Zero();
  J.topLeftCorner<3, 3>().setIdentity();
  Mat4 L;  // ∂(q ⊗ p)/∂p
  core::quat_multiply(q, core::quat_identity(), nullptr, &L);
  J.bottomRightCorner<4, 3>() = 0.5 * L.rightCols<3>();
  return J * sigma * J.transpose();
}

TEST(WorldPoseCovariance, TheFirstProcessReportsItsOwnCovariance) {
  core::RandomSource rng(41);
  WorldPoseCovariance world;
  const Mat7 P = test::random_pose_covariance(rng);
  EXPECT_EQ(world.of(test::random_pose(rng), P), P);
}

TEST(WorldPoseCovariance, AddsTheAnchorsUncertaintyCarriedToThePose) {
  core::RandomSource rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose anchor = test::random_pose(rng);
    const core::Pose T_world_cam = core::compose(anchor, test::random_pose(rng, 0.5, 0.3));
    const core::Pose T_anchor_cam = core::compose(core::inverse(anchor), T_world_cam);
    Mat6 sigma_anchor = test::random_pose_covariance(rng).topLeftCorner<6, 6>();
    // The pose's minimal error as a function of the anchor's minimal perturbation.
    const auto error = [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
      return core::minimal_pose_error(T_world_cam,
                                      core::compose(perturbed(anchor, delta), T_anchor_cam));
    };
    const Eigen::MatrixXd J = test::numerical_jacobian(error, Eigen::VectorXd::Zero(6));
    const Mat6 expected = J * sigma_anchor * J.transpose();

    WorldPoseCovariance world;
    world.anchor(anchor, covariance_over_r_q(anchor.q, sigma_anchor));
    const Mat7 P_process = test::random_pose_covariance(rng);
    const Mat7 P_world = world.of(T_world_cam, P_process);
    EXPECT_EQ(P_world, P_world.transpose());
    const Mat6 actual = core::minimal_pose_covariance(T_world_cam.q, P_world) -
                        core::minimal_pose_covariance(T_world_cam.q, P_process);
    EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm()) << "trial " << trial;
  }
}

TEST(WorldPoseCovariance, DeadReckoningAddsTheStepsCovarianceSeenFromTheWorld) {
  core::RandomSource rng(43);
  const core::Pose T_world_prev = test::random_pose(rng);
  const core::Pose step = test::random_pose(rng, 0.1, 0.1);
  const Mat6 sigma_step = test::random_pose_covariance(rng).topLeftCorner<6, 6>();
  // From an exact pose, the new pose's minimal error is the step's, moved to the world.
  const core::Pose T_world_cur = core::compose(T_world_prev, step);
  const auto error = [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
    return core::minimal_pose_error(T_world_cur,
                                    core::compose(T_world_prev, perturbed(step, delta)));
  };
  const Eigen::MatrixXd J = test::numerical_jacobian(error, Eigen::VectorXd::Zero(6));
  const Mat6 expected = J * sigma_step * J.transpose();
  const Mat7 P = propagate_pose_covariance(T_world_prev, Mat7::Zero(), step,
                                           covariance_over_r_q(step.q, sigma_step));
  EXPECT_EQ(P, P.transpose());
  const Mat6 actual = core::minimal_pose_covariance(T_world_cur.q, P);
  EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm());
}

}  // namespace
}  // namespace ekfslam::pipeline
