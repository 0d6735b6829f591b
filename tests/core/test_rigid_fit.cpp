#include "ekfslam/core/rigid_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <limits>
#include <vector>

#include "ekfslam/core/random.hpp"

namespace ekfslam::core {
namespace {

struct PointSets {
  Pose T_dst_src;
  std::vector<Vec3> src;
  std::vector<Vec3> dst;
};

PointSets make_sets(RandomSource& rng, int n, double noise) {
  PointSets s;
  s.T_dst_src.t = rng.normal_vec3(1.0);
  s.T_dst_src.q = quat_from_rotation_vector(rng.normal_vec3(0.5));
  for (int i = 0; i < n; ++i) {
    const Vec3 p = rng.normal_vec3(2.0) + Vec3(0, 0, 4);
    s.src.push_back(p);
    s.dst.push_back(s.T_dst_src.transform(p) + rng.normal_vec3(noise));
  }
  return s;
}

TEST(RigidFit, RecoversAnExactTransform) {
  RandomSource rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const PointSets s = make_sets(rng, 3 + trial, 0.0);
    const auto T = fit_rigid_transform(s.src, s.dst);
    ASSERT_TRUE(T.has_value());
    EXPECT_LT((T->t - s.T_dst_src.t).norm(), 1e-9);
    EXPECT_LT(rotation_angle_between(T->q, s.T_dst_src.q), 1e-9);
  }
}

TEST(RigidFit, NoisyFitIsCloseAndNeverAReflection) {
  RandomSource rng(22);
  const PointSets s = make_sets(rng, 200, 0.01);
  const auto T = fit_rigid_transform(s.src, s.dst);
  ASSERT_TRUE(T.has_value());
  // 200 points, 1 cm noise, 2 m spread: errors of order 1 cm / sqrt(200)
  EXPECT_LT((T->t - s.T_dst_src.t).norm(), 0.01);
  EXPECT_LT(rotation_angle_between(T->q, s.T_dst_src.q), 0.005);
  EXPECT_NEAR(T->rotation().determinant(), 1.0, 1e-12);
}

TEST(RigidFit, WeightsSelectTheConsistentSubset) {
  RandomSource rng(23);
  PointSets s = make_sets(rng, 20, 0.0);
  std::vector<double> w(s.src.size(), 1.0);
  for (int i = 0; i < 5; ++i) {  // corrupt five pairs, give them zero weight
    s.dst[i] += Vec3(3.0, -2.0, 1.0);
    w[i] = 0.0;
  }
  const auto T = fit_rigid_transform(s.src, s.dst, w);
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->t - s.T_dst_src.t).norm(), 1e-9);
  const auto unweighted = fit_rigid_transform(s.src, s.dst);
  ASSERT_TRUE(unweighted.has_value());
  EXPECT_GT((unweighted->t - s.T_dst_src.t).norm(), 0.1);
}

TEST(RigidFit, DegenerateInputIsAFailureValue) {
  const std::vector<Vec3> two = {Vec3(0, 0, 1), Vec3(1, 0, 1)};
  EXPECT_FALSE(fit_rigid_transform(two, two).has_value());

  std::vector<Vec3> line;
  for (int i = 0; i < 10; ++i) {
    line.push_back(Vec3(0.1 * i, 0.2 * i, 1.0 + 0.3 * i));
  }
  EXPECT_FALSE(fit_rigid_transform(line, line).has_value());

  const std::vector<Vec3> same(5, Vec3(1, 2, 3));
  EXPECT_FALSE(fit_rigid_transform(same, same).has_value());

  const std::vector<Vec3> tri = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  const std::vector<Vec3> tri_short = {Vec3(0, 0, 1), Vec3(1, 0, 1)};
  EXPECT_FALSE(fit_rigid_transform(tri, tri_short).has_value());
  EXPECT_TRUE(fit_rigid_transform(tri, tri).has_value());

  std::vector<Vec3> with_nan = tri;
  with_nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fit_rigid_transform(with_nan, tri).has_value());

  const std::vector<double> bad_weights = {1.0, -1.0, 1.0};
  EXPECT_FALSE(fit_rigid_transform(tri, tri, bad_weights).has_value());
  const std::vector<double> two_positive = {1.0, 0.0, 1.0};
  EXPECT_FALSE(fit_rigid_transform(tri, tri, two_positive).has_value());
}

}  // namespace
}  // namespace ekfslam::core
