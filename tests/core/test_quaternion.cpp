#include "ekfslam/core/quaternion.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "ekfslam/core/random.hpp"
#include "support/numerical_jacobian.hpp"

namespace ekfslam::core {
namespace {

using test::numerical_jacobian;

constexpr double kJacobianTolerance = 1e-7;
constexpr int kSamples = 20;

Quat random_unit_quat(RandomSource& rng) {
  Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

Vec4 as4(const VecX& x) {
  return Vec4(x[0], x[1], x[2], x[3]);
}
Vec3 as3(const VecX& x) {
  return Vec3(x[0], x[1], x[2]);
}

TEST(Skew, IsTheCrossProductMatrix) {
  RandomSource rng(9);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 v = rng.normal_vec3();
    const Vec3 w = rng.normal_vec3();
    EXPECT_TRUE((skew(v) * w).isApprox(v.cross(w), 1e-14));
    EXPECT_TRUE(skew(v).transpose().isApprox(-skew(v)));
  }
}

TEST(Quaternion, MultiplyMatchesEigenHamiltonProduct) {
  RandomSource rng(1);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Quat p = random_unit_quat(rng);
    const Eigen::Quaterniond eq(q[0], q[1], q[2], q[3]);
    const Eigen::Quaterniond ep(p[0], p[1], p[2], p[3]);
    const Eigen::Quaterniond e = eq * ep;
    EXPECT_TRUE(quat_multiply(q, p).isApprox(Quat(e.w(), e.x(), e.y(), e.z()), 1e-12));
  }
}

TEST(Quaternion, RotationMatrixMatchesEigenAndIsOrthonormal) {
  RandomSource rng(2);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Mat3 R = rotation_matrix(q);
    const Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
    EXPECT_TRUE(R.isApprox(e.toRotationMatrix(), 1e-12));
    EXPECT_TRUE((R * R.transpose()).isApprox(Mat3::Identity(), 1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(Quaternion, MultiplyJacobiansMatchNumerical) {
  RandomSource rng(3);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Quat p = random_unit_quat(rng);
    Mat4 J_q, J_p;
    quat_multiply(q, p, &J_q, &J_p);
    const MatX N_q =
        numerical_jacobian([&](const VecX& x) -> VecX { return quat_multiply(as4(x), p); }, q);
    const MatX N_p =
        numerical_jacobian([&](const VecX& x) -> VecX { return quat_multiply(q, as4(x)); }, p);
    EXPECT_LT((J_q - N_q).cwiseAbs().maxCoeff(), kJacobianTolerance);
    EXPECT_LT((J_p - N_p).cwiseAbs().maxCoeff(), kJacobianTolerance);
  }
}

TEST(Quaternion, RotateJacobiansMatchNumerical) {
  RandomSource rng(4);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Vec3 v = rng.normal_vec3(2.0);
    Mat34 J_q;
    Mat3 J_v;
    const Vec3 out = rotate(q, v, &J_q, &J_v);
    EXPECT_TRUE(out.isApprox(rotation_matrix(q) * v, 1e-12));
    const MatX N_q =
        numerical_jacobian([&](const VecX& x) -> VecX { return rotate(as4(x), v); }, q);
    const MatX N_v =
        numerical_jacobian([&](const VecX& x) -> VecX { return rotate(q, as3(x)); }, v);
    EXPECT_LT((J_q - N_q).cwiseAbs().maxCoeff(), kJacobianTolerance);
    EXPECT_LT((J_v - N_v).cwiseAbs().maxCoeff(), kJacobianTolerance);
  }
}

TEST(Quaternion, RotateInverseJacobiansMatchNumerical) {
  RandomSource rng(5);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Vec3 v = rng.normal_vec3(2.0);
    Mat34 J_q;
    Mat3 J_v;
    const Vec3 out = rotate_inverse(q, v, &J_q, &J_v);
    EXPECT_TRUE(out.isApprox(rotation_matrix(q).transpose() * v, 1e-12));
    EXPECT_TRUE(rotate(q, out).isApprox(v, 1e-12));
    const MatX N_q =
        numerical_jacobian([&](const VecX& x) -> VecX { return rotate_inverse(as4(x), v); }, q);
    const MatX N_v =
        numerical_jacobian([&](const VecX& x) -> VecX { return rotate_inverse(q, as3(x)); }, v);
    EXPECT_LT((J_q - N_q).cwiseAbs().maxCoeff(), kJacobianTolerance);
    EXPECT_LT((J_v - N_v).cwiseAbs().maxCoeff(), kJacobianTolerance);
  }
}

TEST(Quaternion, NormalizeJacobianMatchesNumericalOffTheUnitSphere) {
  RandomSource rng(6);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng) * rng.uniform(0.5, 2.0);
    Mat4 J;
    const Quat n = quat_normalize(q, &J);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    const MatX N =
        numerical_jacobian([&](const VecX& x) -> VecX { return quat_normalize(as4(x)); }, q);
    EXPECT_LT((J - N).cwiseAbs().maxCoeff(), kJacobianTolerance);
  }
}

TEST(Quaternion, RotationVectorRoundTripAndKnownAngle) {
  RandomSource rng(7);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 axis = rng.normal_vec3().normalized();
    const double angle = rng.uniform(0.0, std::numbers::pi * 0.999);
    const Vec3 rv = axis * angle;
    const Quat q = quat_from_rotation_vector(rv);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_TRUE(rotation_vector(q).isApprox(rv, 1e-10));
    const Eigen::AngleAxisd aa(angle, axis);
    EXPECT_TRUE(rotation_matrix(q).isApprox(aa.toRotationMatrix(), 1e-12));
  }
  // tiny angles keep their precision
  const Vec3 small(1e-10, -2e-10, 3e-10);
  EXPECT_TRUE(rotation_vector(quat_from_rotation_vector(small)).isApprox(small, 1e-9));
  // 90° about z maps x to y
  const Quat qz = quat_from_rotation_vector(Vec3(0, 0, std::numbers::pi / 2));
  EXPECT_TRUE(rotate(qz, Vec3(1, 0, 0)).isApprox(Vec3(0, 1, 0), 1e-12));
}

TEST(Quaternion, FromRotationMatrixAndAngleBetween) {
  RandomSource rng(8);
  for (int i = 0; i < kSamples; ++i) {
    const Quat q = random_unit_quat(rng);
    const Quat back = quat_from_rotation_matrix(rotation_matrix(q));
    EXPECT_GE(back[0], 0.0);
    EXPECT_NEAR(std::abs(back.dot(q)), 1.0, 1e-12);  // same rotation up to sign
    EXPECT_NEAR(rotation_angle_between(q, back), 0.0, 1e-7);
  }
  const Quat a = quat_identity();
  const Quat b = quat_from_rotation_vector(Vec3(0.3, 0.0, 0.0));
  EXPECT_NEAR(rotation_angle_between(a, b), 0.3, 1e-12);
  EXPECT_NEAR(rotation_angle_between(a, -b), 0.3, 1e-12);  // sign does not matter
}

}  // namespace
}  // namespace ekfslam::core
