#pragma once
// Small hand-made trajectories for the metric tests.

#include <cmath>
#include <numbers>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval::test {

inline double deg(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

inline core::Pose make_pose(const Vec3& t, const Vec3& rotation_vector = Vec3::Zero()) {
  core::Pose T;
  T.t = t;
  T.q = core::quat_from_rotation_vector(rotation_vector);
  return T;
}

inline io::StampedPose stamped(double timestamp, const core::Pose& T_world_cam) {
  return {timestamp, T_world_cam};
}

/// The 6×6 pose covariance diag(σ_p² I₃, σ_θ² I₃) in the minimal coordinates [δr; δθ].
inline Mat6 diagonal_covariance(double sigma_position_m, double sigma_rotation_rad) {
  Mat6 C = Mat6::Zero();
  C.diagonal() << Vec3::Constant(sigma_position_m * sigma_position_m),
      Vec3::Constant(sigma_rotation_rad * sigma_rotation_rad);
  return C;
}

/// Stamps only, every pose at the origin.
inline io::Trajectory at_stamps(const std::vector<double>& stamps) {
  io::Trajectory trajectory;
  for (const double t : stamps) {
    trajectory.push_back(stamped(t, core::Pose{}));
  }
  return trajectory;
}

/// T ∘ every pose (the same trajectory seen from another world frame).
inline io::Trajectory transformed(const core::Pose& T, io::Trajectory trajectory) {
  for (io::StampedPose& pose : trajectory) {
    pose.T_world_cam = core::compose(T, pose.T_world_cam);
  }
  return trajectory;
}

}  // namespace ekfslam::eval::test
