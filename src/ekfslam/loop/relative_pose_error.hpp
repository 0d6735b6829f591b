#pragma once
// The error of a relative-pose measurement between two poses of the pose graph, in the
// minimal coordinates its information matrix is given in (docs/loop_closure.md):
//   e = [R_iᵀ (t_j − t_i) − t_ij;  δθ],   q_i* ⊗ q_j = q_ij ⊗ exp(δθ)  (δθ the exact log),
// the translation error in frame i and the rotation error in the measured frame j — the
// coordinates of core::minimal_pose_error() applied to T_i_j. Templated on the scalar so
// that Ceres differentiates it automatically (no analytic Jacobian to keep in step).

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ekfslam::loop {

/// e (6) of the measurement (t_ij, q_ij) between T_world_i = (t_i, q_i) and
/// T_world_j = (t_j, q_j); quaternions as Eigen stores them (x, y, z, w), unit norm.
template <typename T>
Eigen::Matrix<T, 6, 1> relative_pose_error(const Eigen::Matrix<T, 3, 1>& t_i,
                                           const Eigen::Quaternion<T>& q_i,
                                           const Eigen::Matrix<T, 3, 1>& t_j,
                                           const Eigen::Quaternion<T>& q_j,
                                           const Eigen::Vector3d& t_ij,
                                           const Eigen::Quaterniond& q_ij) {
  const Eigen::Quaternion<T> q_i_inverse = q_i.conjugate();
  const Eigen::Quaternion<T> q_ij_predicted = q_i_inverse * q_j;
  const Eigen::Quaternion<T> q_error = q_ij.template cast<T>().conjugate() * q_ij_predicted;
  Eigen::Matrix<T, 6, 1> e;
  e.template head<3>() = q_i_inverse * (t_j - t_i) - t_ij.template cast<T>();
  // δθ = log(q_error) (core::rotation_vector; ≈ 2 vec(q_error) for small errors), with
  // derivatives that stay finite at δθ = 0.
  const T q_error_wxyz[4] = {q_error.w(), q_error.x(), q_error.y(), q_error.z()};
  T rotation[3];
  ceres::QuaternionToAngleAxis(q_error_wxyz, rotation);
  e.template tail<3>() = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(rotation);
  return e;
}

/// The Ceres cost of one edge: the whitened error Lᵀ e with information Ω = L Lᵀ.
struct RelativePoseCost {
  Eigen::Vector3d t_ij;
  Eigen::Quaterniond q_ij;
  Eigen::Matrix<double, 6, 6> sqrt_information_transposed;  ///< Lᵀ

  template <typename T>
  bool operator()(const T* t_i_data, const T* q_i_data, const T* t_j_data, const T* q_j_data,
                  T* residual_data) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(t_i_data);
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(q_i_data);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_j(t_j_data);
    const Eigen::Map<const Eigen::Quaternion<T>> q_j(q_j_data);
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_data);
    residual = sqrt_information_transposed.template cast<T>() *
               relative_pose_error<T>(t_i, q_i, t_j, q_j, t_ij, q_ij);
    return true;
  }
};

}  // namespace ekfslam::loop
