#pragma once
// Random poses and pose covariances for the tests of pose math, from a seeded source.

#include <Eigen/Core>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"

namespace ekfslam::test {

/// Position ~N(0, σ_t² I), rotation vector ~N(0, σ_r² I).
inline core::Pose random_pose(core::RandomSource& rng, double sigma_t = 1.0, double sigma_r = 1.0) {
  return {rng.normal_vec3(sigma_t), core::quat_from_rotation_vector(rng.normal_vec3(sigma_r))};
}

/// A dense positive-definite 7×7 covariance over [r, q]: A Aᵀ + 10⁻³ I, A ~N(0, 0.1²).
inline Mat7 random_pose_covariance(core::RandomSource& rng) {
  Mat7 A;
  for (Eigen::Index r = 0; r < 7; ++r) {
    for (Eigen::Index c = 0; c < 7; ++c) {
      A(r, c) = rng.normal(0.0, 0.1);
    }
  }
  return A * A.transpose() + 1e-3 * Mat7::Identity();
}

}  // namespace ekfslam::test
