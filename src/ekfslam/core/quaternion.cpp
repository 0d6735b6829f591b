#include "ekfslam/core/quaternion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ekfslam::core {
namespace {

// Jacobian of (w² − |u|²) v + 2 (u·v) u + sign · 2 w (u × v) with respect to [w, u].
Mat34 rotation_jacobian_q(const Quat& q, const Vec3& v, double sign) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  Mat34 J;
  J.col(0) = 2.0 * w * v + sign * 2.0 * u.cross(v);
  J.rightCols<3>() = -2.0 * v * u.transpose() + 2.0 * u.dot(v) * Mat3::Identity() +
                     2.0 * u * v.transpose() - sign * 2.0 * w * skew(v);
  return J;
}

}  // namespace

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Quat quat_identity() {
  return Quat(1.0, 0.0, 0.0, 0.0);
}

Quat quat_conjugate(const Quat& q) {
  return Quat(q[0], -q[1], -q[2], -q[3]);
}

Quat quat_multiply(const Quat& q, const Quat& p, Mat4* J_out_q, Mat4* J_out_p) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double a = p[0], b = p[1], c = p[2], d = p[3];
  // q ⊗ p = L(q) p = R(p) q
  Mat4 L;
  L << w, -x, -y, -z,  //
      x, w, -z, y,     //
      y, z, w, -x,     //
      z, -y, x, w;
  if (J_out_q) {
    *J_out_q << a, -b, -c, -d,  //
        b, a, d, -c,            //
        c, -d, a, b,            //
        d, c, -b, a;
  }
  if (J_out_p) {
    *J_out_p = L;
  }
  return L * p;
}

Mat3 rotation_matrix(const Quat& q) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  return (w * w - u.squaredNorm()) * Mat3::Identity() + 2.0 * u * u.transpose() + 2.0 * w * skew(u);
}

Vec3 rotate(const Quat& q, const Vec3& v, Mat34* J_out_q, Mat3* J_out_v) {
  const Mat3 R = rotation_matrix(q);
  if (J_out_q) {
    *J_out_q = rotation_jacobian_q(q, v, +1.0);
  }
  if (J_out_v) {
    *J_out_v = R;
  }
  return R * v;
}

Vec3 rotate_inverse(const Quat& q, const Vec3& v, Mat34* J_out_q, Mat3* J_out_v) {
  const Mat3 Rt = rotation_matrix(q).transpose();
  if (J_out_q) {
    *J_out_q = rotation_jacobian_q(q, v, -1.0);
  }
  if (J_out_v) {
    *J_out_v = Rt;
  }
  return Rt * v;
}

Quat quat_normalize(const Quat& q, Mat4* J_out_q) {
  const double n = q.norm();
  const Quat qn = q / n;
  if (J_out_q) {
    *J_out_q = (Mat4::Identity() - qn * qn.transpose()) / n;
  }
  return qn;
}

Quat quat_from_rotation_vector(const Vec3& rotation_vector) {
  const double theta = rotation_vector.norm();
  const double half = 0.5 * theta;
  // sin(θ/2)/θ, with its series near 0
  const double s = theta < 1e-8 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  Quat q;
  q << std::cos(half), s * rotation_vector;
  return q;
}

Vec3 rotation_vector(const Quat& q_in) {
  const Quat q = q_in[0] < 0.0 ? Quat(-q_in) : q_in;
  const Vec3 u = q.tail<3>();
  const double n = u.norm();
  if (n < 1e-12) {
    return 2.0 * u / q[0];
  }
  const double theta = 2.0 * std::atan2(n, q[0]);
  return (theta / n) * u;
}

Quat quat_from_rotation_matrix(const Mat3& R) {
  const Eigen::Quaterniond e(R);
  Quat q(e.w(), e.x(), e.y(), e.z());
  q.normalize();
  return q[0] < 0.0 ? Quat(-q) : q;
}

double rotation_angle_between(const Quat& a, const Quat& b) {
  return rotation_vector(quat_multiply(quat_conjugate(a), b)).norm();
}

}  // namespace ekfslam::core
