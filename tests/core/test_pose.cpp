#include "ekfslam/core/pose.hpp"

#include <gtest/gtest.h>

#include "ekfslam/core/random.hpp"

namespace ekfslam::core {
namespace {

Pose random_pose(RandomSource& rng) {
  Pose T;
  T.t = rng.normal_vec3(3.0);
  T.q = quat_from_rotation_vector(rng.normal_vec3(1.0));
  return T;
}

TEST(Pose, ComposeMatchesMatrixProduct) {
  RandomSource rng(11);
  for (int i = 0; i < 10; ++i) {
    const Pose A = random_pose(rng);
    const Pose B = random_pose(rng);
    EXPECT_TRUE(to_matrix(compose(A, B)).isApprox(to_matrix(A) * to_matrix(B), 1e-12));
  }
}

TEST(Pose, InverseUndoesTheTransform) {
  RandomSource rng(12);
  for (int i = 0; i < 10; ++i) {
    const Pose A = random_pose(rng);
    const Vec3 p = rng.normal_vec3(5.0);
    EXPECT_TRUE(inverse(A).transform(A.transform(p)).isApprox(p, 1e-12));
    EXPECT_TRUE(to_matrix(compose(A, inverse(A))).isApprox(Mat4::Identity(), 1e-12));
  }
}

}  // namespace
}  // namespace ekfslam::core
