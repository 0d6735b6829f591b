// The minimal pose error and covariance of core/pose_error.hpp against the numerical Jacobian.

#include "ekfslam/core/pose_error.hpp"

#include <gtest/gtest.h>

#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::core {
namespace {

TEST(PoseError, MinimalCovarianceIsTheErrorsJacobianAppliedToP) {
  RandomSource rng(31);
  for (int trial = 0; trial < 5; ++trial) {
    const Pose estimate = test::random_pose(rng);
    // e(truth) near truth = estimate, as a function of the truth's [r, q].
    const auto error = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      const Pose truth{x.head<3>(), Quat(x.tail<4>())};
      return minimal_pose_error(estimate, truth);
    };
    Eigen::VectorXd x(7);
    x << estimate.t, estimate.q;
    const Eigen::MatrixXd J = test::numerical_jacobian(error, x);
    const Mat7 P = test::random_pose_covariance(rng);
    const Mat6 expected = J * P * J.transpose();
    const Mat6 actual = minimal_pose_covariance(estimate.q, P);
    EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm()) << "trial " << trial;
  }
}

TEST(PoseError, IsThePositionAndTheRotationVectorInTheEstimatedFrame) {
  RandomSource rng(32);
  const Pose estimate = test::random_pose(rng);
  const Pose truth{estimate.t + Vec3(0.02, -0.01, 0.0),
                   quat_multiply(estimate.q, quat_from_rotation_vector(Vec3(0.0, 0.003, 0.01)))};
  const Vec6 e = minimal_pose_error(estimate, truth);
  EXPECT_LT((e.head<3>() - Vec3(0.02, -0.01, 0.0)).norm(), 1e-12);
  EXPECT_LT((e.tail<3>() - Vec3(0.0, 0.003, 0.01)).norm(), 1e-12);
}

}  // namespace
}  // namespace ekfslam::core
