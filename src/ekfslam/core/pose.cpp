#include "ekfslam/core/pose.hpp"

namespace ekfslam::core {

Pose compose(const Pose& T_a_b, const Pose& T_b_c) {
  Pose T_a_c;
  T_a_c.t = T_a_b.transform(T_b_c.t);
  T_a_c.q = quat_normalize(quat_multiply(T_a_b.q, T_b_c.q));
  return T_a_c;
}

Pose inverse(const Pose& T_a_b) {
  Pose T_b_a;
  T_b_a.q = quat_conjugate(T_a_b.q);
  T_b_a.t = -rotate(T_b_a.q, T_a_b.t);
  return T_b_a;
}

Mat4 to_matrix(const Pose& T) {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = T.rotation();
  M.topRightCorner<3, 1>() = T.t;
  return M;
}

}  // namespace ekfslam::core
