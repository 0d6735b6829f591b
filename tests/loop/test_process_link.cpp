// The covariances of the pose graph's edges (loop/process_link.hpp): compounding against the
// composition's Jacobian and a Monte-Carlo run, the increment between two poses of one
// process (covariance_between) as the inverse of compounding, and every result usable as an
// edge's covariance (finite, positive definite).

#include "ekfslam/loop/process_link.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <limits>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::loop {
namespace {

/// T ⊕ δ in the minimal coordinates: (t + δt, q ⊗ exp(δθ)).
core::Pose perturb(const core::Pose& T, const Vec6& d) {
  return {T.t + d.head<3>(),
          core::quat_multiply(T.q, core::quat_from_rotation_vector(d.tail<3>()))};
}

Mat6 random_covariance(core::RandomSource& rng, double sigma) {
  Mat6 A;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      A(r, c) = rng.normal(0.0, sigma);
    }
  }
  return A * A.transpose();
}

bool positive_definite(const Mat6& C) {
  return C.allFinite() && Eigen::LLT<Mat6>(C).info() == Eigen::Success;
}

/// A sample of N(0, C).
Vec6 sample(const Mat6& C, core::RandomSource& rng) {
  const Eigen::LLT<Mat6> llt(C);
  Vec6 z;
  for (int i = 0; i < 6; ++i) {
    z(i) = rng.normal(0.0, 1.0);
  }
  return llt.matrixL() * z;
}

TEST(ProcessLink, CompoundCovarianceIsTheCompositionsJacobian) {
  core::RandomSource rng(41);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose T_ab = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_bc = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_ac = core::compose(T_ab, T_bc);
    const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      const core::Pose T = core::compose(perturb(T_ab, d.head<6>()), perturb(T_bc, d.tail<6>()));
      return core::minimal_pose_error(T_ac, T);
    };
    const Eigen::MatrixXd J = test::numerical_jacobian(f, Eigen::VectorXd::Zero(12));
    const Mat6 C_ab = random_covariance(rng, 0.1);
    const Mat6 C_bc = random_covariance(rng, 0.1);
    const Mat6 expected = J.leftCols<6>() * C_ab * J.leftCols<6>().transpose() +
                          J.rightCols<6>() * C_bc * J.rightCols<6>().transpose();
    EXPECT_LT((compound_covariance(T_ab, C_ab, T_bc, C_bc) - expected).norm(),
              1e-6 * expected.norm())
        << "trial " << trial;
  }
}

TEST(ProcessLink, CompoundCovarianceMatchesMonteCarlo) {
  // Small errors (1 cm, 0.01 rad): first order holds; 20 000 samples, the sample covariance
  // within 5 % of the prediction (relative Frobenius norm; the sampling error is ~2 %).
  core::RandomSource rng(53);
  for (int trial = 0; trial < 3; ++trial) {
    const core::Pose T_ab = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_bc = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_ac = core::compose(T_ab, T_bc);
    const Mat6 C_ab = random_covariance(rng, 0.005) + 1e-5 * Mat6::Identity();
    const Mat6 C_bc = random_covariance(rng, 0.005) + 1e-5 * Mat6::Identity();
    const int n = 20000;
    Mat6 sum = Mat6::Zero();
    for (int i = 0; i < n; ++i) {
      const core::Pose T =
          core::compose(perturb(T_ab, sample(C_ab, rng)), perturb(T_bc, sample(C_bc, rng)));
      const Vec6 e = core::minimal_pose_error(T_ac, T);
      sum += e * e.transpose();
    }
    const Mat6 sampled = sum / static_cast<double>(n);
    const Mat6 predicted = compound_covariance(T_ab, C_ab, T_bc, C_bc);
    EXPECT_LT((sampled - predicted).norm(), 0.05 * predicted.norm()) << "trial " << trial;
  }
}

TEST(ProcessLink, CovarianceBetweenInvertsCompounding) {
  // Dead reckoning: T_a_j = T_a_i ∘ T_i_j with independent errors; from the two poses'
  // covariances relative to the anchor, covariance_between gives back the increment's.
  core::RandomSource rng(59);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose T_a_i = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_i_j = test::random_pose(rng, 0.5, 0.3);
    const core::Pose T_a_j = core::compose(T_a_i, T_i_j);
    const Mat6 C_ai = random_covariance(rng, 0.05) + 1e-4 * Mat6::Identity();
    const Mat6 C_ij = random_covariance(rng, 0.02) + 1e-4 * Mat6::Identity();
    const Mat6 C_aj = compound_covariance(T_a_i, C_ai, T_i_j, C_ij);
    const Mat6 between = covariance_between(T_a_i, C_ai, T_a_j, C_aj, 0.0, 0.0);
    EXPECT_LT((between - C_ij).norm(), 1e-9 * C_ij.norm()) << "trial " << trial;
    // With the default floors: C_ij + diag(1 mm², 10⁻⁸ rad²).
    const Mat6 floored = covariance_between(T_a_i, C_ai, T_a_j, C_aj);
    const Vec6 floor = (Vec6() << 1e-6, 1e-6, 1e-6, 1e-8, 1e-8, 1e-8).finished();
    EXPECT_LT((floored - C_ij - Mat6(floor.asDiagonal())).norm(), 1e-9 * C_ij.norm());
  }
}

TEST(ProcessLink, CovarianceBetweenMatchesMonteCarloOfTheIncrement) {
  // The same dead reckoning sampled: the sample covariance of the increment's error (from the
  // sampled poses i and j) against covariance_between of the two poses' sample covariances.
  core::RandomSource rng(61);
  const core::Pose T_a_i = test::random_pose(rng, 2.0, 1.0);
  const core::Pose T_i_j = test::random_pose(rng, 0.5, 0.3);
  const core::Pose T_a_j = core::compose(T_a_i, T_i_j);
  const Mat6 C_ai = random_covariance(rng, 0.005) + 1e-5 * Mat6::Identity();
  const Mat6 C_ij = random_covariance(rng, 0.003) + 1e-5 * Mat6::Identity();
  const int n = 20000;
  Mat6 S_i = Mat6::Zero(), S_j = Mat6::Zero(), S_ij = Mat6::Zero();
  for (int k = 0; k < n; ++k) {
    const core::Pose Ti = perturb(T_a_i, sample(C_ai, rng));
    const core::Pose Tj = core::compose(Ti, perturb(T_i_j, sample(C_ij, rng)));
    const Vec6 e_i = core::minimal_pose_error(T_a_i, Ti);
    const Vec6 e_j = core::minimal_pose_error(T_a_j, Tj);
    const Vec6 e_ij = core::minimal_pose_error(T_i_j, core::compose(core::inverse(Ti), Tj));
    S_i += e_i * e_i.transpose();
    S_j += e_j * e_j.transpose();
    S_ij += e_ij * e_ij.transpose();
  }
  const double N = static_cast<double>(n);
  const Mat6 between = covariance_between(T_a_i, S_i / N, T_a_j, S_j / N, 0.0, 0.0);
  EXPECT_LT((between - S_ij / N).norm(), 0.1 * (S_ij / N).norm());
  EXPECT_LT((S_ij / N - C_ij).norm(), 0.05 * C_ij.norm());
}

TEST(ProcessLink, CovarianceBetweenIsAlwaysUsable) {
  core::RandomSource rng(67);
  const core::Pose T_a_i = test::random_pose(rng, 2.0, 1.0);
  const core::Pose T_a_j = test::random_pose(rng, 2.0, 1.0);
  // A filter that re-observed its map: j more certain than i, the difference indefinite.
  const Mat6 C_ai = random_covariance(rng, 0.1) + 1e-2 * Mat6::Identity();
  const Mat6 C_aj = 1e-4 * Mat6::Identity();
  const Mat6 C = covariance_between(T_a_i, C_ai, T_a_j, C_aj);
  EXPECT_TRUE(positive_definite(C));
  EXPECT_LT((C - C.transpose()).norm(), 1e-15);
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(C);
  EXPECT_GE(eigen.eigenvalues().minCoeff(), 1e-8 * (1.0 - 1e-9));  // at least the floor
  // A broken covariance (SPEC §8): 1 m², 1 rad².
  Mat6 broken = C_aj;
  broken(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(covariance_between(T_a_i, C_ai, T_a_j, broken), Mat6::Identity());
  EXPECT_EQ(usable_covariance(broken), Mat6::Identity());
  EXPECT_EQ(usable_covariance(-Mat6::Identity()), Mat6::Identity());
  EXPECT_EQ(usable_covariance(C_ai), C_ai);
}

TEST(ProcessLink, RelativePoseCovarianceIsTheRelativePosesJacobian) {
  core::RandomSource rng(43);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose T_wa = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_wc = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_ac = core::compose(core::inverse(T_wa), T_wc);
    const auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      const core::Pose T{x.head<3>(), Quat(x.tail<4>())};
      return core::minimal_pose_error(T_ac, core::compose(core::inverse(T_wa), T));
    };
    Eigen::VectorXd x(7);
    x << T_wc.t, T_wc.q;
    const Eigen::MatrixXd J = test::numerical_jacobian(f, x);
    const Mat7 P = test::random_pose_covariance(rng);
    const Mat6 expected = J * P * J.transpose();
    EXPECT_LT((relative_pose_covariance(T_wa, T_wc, P) - expected).norm(), 1e-6 * expected.norm())
        << "trial " << trial;
  }
}

TEST(ProcessLink, MakeLinkFloorsAndReplacesABrokenCovariance) {
  core::RandomSource rng(71);
  pipeline::FilterProcess ended;
  ended.T_world_anchor = test::random_pose(rng, 2.0, 1.0);
  ended.T_world_cam = test::random_pose(rng, 2.0, 1.0);
  ended.pose_covariance = Mat7::Zero();  // exact: only the floors remain
  const core::Pose T_next = test::random_pose(rng, 2.0, 1.0);
  const RelativePose link = make_link(ended, T_next);
  EXPECT_LT((link.T_a_b.t - core::compose(core::inverse(ended.T_world_anchor), T_next).t).norm(),
            1e-12);
  EXPECT_NEAR(link.covariance(0, 0), 1e-6, 1e-15);
  EXPECT_NEAR(link.covariance(5, 5), 1e-8, 1e-15);
  EXPECT_TRUE(positive_definite(link.covariance));
  ended.pose_covariance(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(make_link(ended, T_next).covariance, Mat6::Identity());
}

TEST(ProcessLink, InverseCovarianceIsTheInversesJacobian) {
  core::RandomSource rng(44);
  for (int trial = 0; trial < 5; ++trial) {
    const core::Pose T_ab = test::random_pose(rng, 2.0, 1.0);
    const core::Pose T_ba = core::inverse(T_ab);
    const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return core::minimal_pose_error(T_ba, core::inverse(perturb(T_ab, d)));
    };
    const Eigen::MatrixXd J = test::numerical_jacobian(f, Eigen::VectorXd::Zero(6));
    const Mat6 C_ab = random_covariance(rng, 0.1);
    const Mat6 expected = J * C_ab * J.transpose();
    EXPECT_LT((inverse_covariance(T_ab, C_ab) - expected).norm(), 1e-6 * expected.norm())
        << "trial " << trial;
    // Inverting twice is the identity, the covariance included.
    const RelativePose back = invert(invert({T_ab, C_ab}));
    EXPECT_LT((back.T_a_b.t - T_ab.t).norm(), 1e-12);
    EXPECT_LT((back.covariance - C_ab).norm(), 1e-12 * C_ab.norm());
    // A pose composed with its inverse: identity, with the two covariances compounded.
    const RelativePose loop = compose({T_ab, C_ab}, invert({T_ab, C_ab}));
    EXPECT_LT(loop.T_a_b.t.norm(), 1e-12);
    EXPECT_LT(
        (loop.covariance - compound_covariance(T_ab, C_ab, T_ba, inverse_covariance(T_ab, C_ab)))
            .norm(),
        1e-15 * C_ab.norm());
  }
}

TEST(ProcessLink, FusedMeasurementsAreTheInformationWeightedMean) {
  core::RandomSource rng(45);
  const core::Pose T = test::random_pose(rng, 2.0, 1.0);
  const Mat6 C_a = random_covariance(rng, 0.1) + 1e-4 * Mat6::Identity();
  const Mat6 C_b = random_covariance(rng, 0.1) + 1e-4 * Mat6::Identity();
  const Mat6 O_a = C_a.inverse();
  const Mat6 O_b = C_b.inverse();
  {
    // The same measurement twice: unchanged, the information doubled.
    core::Pose fused = T;
    Mat6 O = O_a;
    fuse_measurements(fused, O, T, O_a);
    EXPECT_LT((fused.t - T.t).norm(), 1e-12);
    EXPECT_LT(core::rotation_angle_between(fused.q, T.q), 1e-12);
    EXPECT_LT((O - 2.0 * O_a).norm(), 1e-9 * O_a.norm());
  }
  {
    // Translations alone (rotations equal): the fusion is linear, the weighted mean exactly.
    const core::Pose T_b{T.t + Vec3(0.3, -0.2, 0.1), T.q};
    core::Pose fused = T;
    Mat6 O = O_a;
    fuse_measurements(fused, O, T_b, O_b);
    Vec6 delta = Vec6::Zero();
    delta.head<3>() = T_b.t - T.t;
    const Vec6 expected = (O_a + O_b).ldlt().solve(O_b * delta);
    EXPECT_LT((fused.t - (T.t + expected.head<3>())).norm(), 1e-9);
    EXPECT_LT(
        core::rotation_angle_between(
            fused.q, core::quat_multiply(T.q, core::quat_from_rotation_vector(expected.tail<3>()))),
        1e-9);
  }
  {
    // A measurement with a thousand times the information wins; the order barely matters
    // for small differences (first order).
    const core::Pose T_b{
        T.t + Vec3(0.01, 0.0, -0.01),
        core::quat_multiply(T.q, core::quat_from_rotation_vector(Vec3(0.005, -0.003, 0.002)))};
    core::Pose ab = T;
    Mat6 O_ab = O_a;
    fuse_measurements(ab, O_ab, T_b, 1000.0 * O_a);
    EXPECT_LT((ab.t - T_b.t).norm(), 1e-4);
    core::Pose x = T;
    Mat6 O_x = O_a;
    fuse_measurements(x, O_x, T_b, O_b);
    core::Pose y = T_b;
    Mat6 O_y = O_b;
    fuse_measurements(y, O_y, T, O_a);
    EXPECT_LT((x.t - y.t).norm(), 1e-4);
    EXPECT_LT(core::rotation_angle_between(x.q, y.q), 1e-4);
  }
  core::Pose fused = T;
  Mat6 O = Mat6::Zero();
  EXPECT_THROW(fuse_measurements(fused, O, T, Mat6::Zero()), InputError);
}

}  // namespace
}  // namespace ekfslam::loop
