#pragma once
// Fixed-size Eigen types used across ekfslam. Quaternions are Hamilton, stored as
// Quat = [w, x, y, z] (scalar first), so that state vectors read [r; q; features...].

#include <Eigen/Core>

namespace ekfslam {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Quat = Eigen::Vector4d;  // [w, x, y, z], Hamilton convention
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat7 = Eigen::Matrix<double, 7, 7>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

}  // namespace ekfslam
