// The error of a relative-pose edge (loop/relative_pose_error.hpp): its coordinates are
// those of core::minimal_pose_error, and Ceres's automatic Jacobian of the whitened cost
// agrees with central differences.

#include "ekfslam/loop/relative_pose_error.hpp"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "ekfslam/core/pose_error.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::loop {
namespace {

Eigen::Quaterniond eigen_quat(const Quat& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Vec6 error_of(const core::Pose& Ti, const core::Pose& Tj, const core::Pose& measured) {
  return relative_pose_error<double>(Ti.t, eigen_quat(Ti.q), Tj.t, eigen_quat(Tj.q), measured.t,
                                     eigen_quat(measured.q));
}

TEST(RelativePoseError, IsZeroAtTheMeasurement) {
  core::RandomSource rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const core::Pose Ti = test::random_pose(rng, 2.0, 1.5);
    const core::Pose Tj = test::random_pose(rng, 2.0, 1.5);
    const core::Pose measured = core::compose(core::inverse(Ti), Tj);
    EXPECT_LT(error_of(Ti, Tj, measured).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(RelativePoseError, IsTheMinimalPoseErrorOfTheRelativePose) {
  // e = minimal_pose_error(measured, T_i_j): the coordinates the information is given in,
  // the same as the pose covariances of the rest of the project.
  core::RandomSource rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const core::Pose Ti = test::random_pose(rng, 2.0, 1.5);
    const core::Pose Tj = test::random_pose(rng, 2.0, 1.5);
    const core::Pose T_i_j = core::compose(core::inverse(Ti), Tj);
    const core::Pose measured = test::random_pose(rng, 0.05, 0.05);
    const core::Pose near{T_i_j.t + measured.t, core::quat_multiply(T_i_j.q, measured.q)};
    const Vec6 expected = core::minimal_pose_error(near, T_i_j);
    EXPECT_LT((error_of(Ti, Tj, near) - expected).norm(), 1e-9 * (1.0 + expected.norm()))
        << "trial " << trial;
  }
}

TEST(RelativePoseError, AutomaticJacobianMatchesCentralDifferences) {
  core::RandomSource rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose Ti = test::random_pose(rng, 2.0, 1.0);
    const core::Pose Tj = test::random_pose(rng, 2.0, 1.0);
    const core::Pose measured =
        core::compose(core::compose(core::inverse(Ti), Tj), test::random_pose(rng, 0.1, 0.1));
    Mat6 A;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        A(r, c) = rng.normal();
      }
    }
    const Mat6 information = A * A.transpose() + Mat6::Identity();
    const Eigen::LLT<Mat6> llt(information);
    const RelativePoseCost functor{measured.t, eigen_quat(measured.q), llt.matrixU()};
    ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4> cost(
        new RelativePoseCost(functor));

    // Ambient parameters [t_i (3), q_i (x y z w), t_j, q_j].
    Eigen::VectorXd x(14);
    const Eigen::Quaterniond qi = eigen_quat(Ti.q);
    const Eigen::Quaterniond qj = eigen_quat(Tj.q);
    x << Ti.t, qi.coeffs(), Tj.t, qj.coeffs();
    const auto residual = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
      Vec6 out;
      functor(p.data(), p.data() + 3, p.data() + 7, p.data() + 10, out.data());
      return out;
    };
    const Eigen::MatrixXd expected = test::numerical_jacobian(residual, x);

    Eigen::Matrix<double, 6, 3, Eigen::RowMajor> J_ti, J_tj;
    Eigen::Matrix<double, 6, 4, Eigen::RowMajor> J_qi, J_qj;
    double* jacobians[] = {J_ti.data(), J_qi.data(), J_tj.data(), J_qj.data()};
    const double* parameters[] = {x.data(), x.data() + 3, x.data() + 7, x.data() + 10};
    Vec6 r;
    ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
    Eigen::MatrixXd actual(6, 14);
    actual << J_ti, J_qi, J_tj, J_qj;
    EXPECT_LT((actual - expected).norm(), 1e-6 * (1.0 + expected.norm())) << "trial " << trial;
    EXPECT_LT((r - residual(x)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace ekfslam::loop
