#include "ekfslam/core/pose_error.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::core {

Vec6 minimal_pose_error(const Pose& estimate, const Pose& truth) {
  Vec6 e;
  e << truth.t - estimate.t, rotation_vector(quat_multiply(quat_conjugate(estimate.q), truth.q));
  return e;
}

Mat6 minimal_pose_covariance(const Quat& q_hat, const Mat7& P_pose) {
  Mat4 L_conj;
  quat_multiply(quat_conjugate(q_hat), quat_identity(), nullptr, &L_conj);
  Eigen::Matrix<double, 6, 7> T = Eigen::Matrix<double, 6, 7>::Zero();
  T.topLeftCorner<3, 3>().setIdentity();
  T.bottomRightCorner<3, 4>() = 2.0 * L_conj.bottomRows<3>();
  return T * P_pose * T.transpose();
}

}  // namespace ekfslam::core
