#pragma once
// A rigid transform T_a_b = (t, q): maps a point from frame b into frame a,
// p_a = R(q) p_b + t. Trajectories store T_world_cam (camera-to-world).

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::core {

struct Pose {
  Vec3 t = Vec3::Zero();
  Quat q = quat_identity();

  /// p_a = R(q) p_b + t.
  Vec3 transform(const Vec3& p_b) const { return rotate(q, p_b) + t; }
  Mat3 rotation() const { return rotation_matrix(q); }
};

/// T_a_c = T_a_b ∘ T_b_c (q renormalized).
Pose compose(const Pose& T_a_b, const Pose& T_b_c);

/// T_b_a from T_a_b.
Pose inverse(const Pose& T_a_b);

/// The 4×4 homogeneous matrix of a pose.
Mat4 to_matrix(const Pose& T);

}  // namespace ekfslam::core
