#pragma once
// Hamilton quaternions q = [w, x, y, z] with analytic Jacobians.
//
// Every function that takes a Jacobian output pointer fills it when it is non-null.
// Jacobians are named output-by-input: J_out_q = d(out)/dq.
//
// rotate() and rotate_inverse() use the quadratic form of R(q) (no normalization
// inside), so their Jacobians are those of that polynomial; callers keep q unit.

#include "ekfslam/core/types.hpp"

namespace ekfslam::core {

/// The cross-product matrix [v]×: skew(v) w = v × w.
Mat3 skew(const Vec3& v);

/// The identity rotation [1, 0, 0, 0].
Quat quat_identity();

/// Conjugate [w, -x, -y, -z] (the inverse of a unit quaternion).
Quat quat_conjugate(const Quat& q);

/// Hamilton product q ⊗ p, with d(q⊗p)/dq and d(q⊗p)/dp (both 4×4, bilinear).
Quat quat_multiply(const Quat& q, const Quat& p, Mat4* J_out_q = nullptr, Mat4* J_out_p = nullptr);

/// Rotation matrix R(q) of a unit quaternion (quadratic form).
Mat3 rotation_matrix(const Quat& q);

/// R(q) v, with d/dq (3×4) and d/dv (3×3, = R(q)).
Vec3 rotate(const Quat& q, const Vec3& v, Mat34* J_out_q = nullptr, Mat3* J_out_v = nullptr);

/// R(q)ᵀ v, with d/dq (3×4) and d/dv (3×3, = R(q)ᵀ).
Vec3 rotate_inverse(const Quat& q, const Vec3& v, Mat34* J_out_q = nullptr,
                    Mat3* J_out_v = nullptr);

/// q / |q|, with d(q/|q|)/dq = (I − q̂ q̂ᵀ) / |q|. Requires |q| > 0.
Quat quat_normalize(const Quat& q, Mat4* J_out_q = nullptr);

/// Unit quaternion of a rotation vector (axis · angle, rad); exact for small angles.
Quat quat_from_rotation_vector(const Vec3& rotation_vector);

/// Rotation vector (axis · angle, angle in [0, π]) of a unit quaternion.
Vec3 rotation_vector(const Quat& q);

/// Unit quaternion of a rotation matrix (orthonormal input), w ≥ 0.
Quat quat_from_rotation_matrix(const Mat3& R);

/// Angle of the rotation between two unit quaternions [rad], in [0, π].
double rotation_angle_between(const Quat& a, const Quat& b);

}  // namespace ekfslam::core
