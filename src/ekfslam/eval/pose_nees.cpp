#include "ekfslam/eval/pose_nees.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::eval {

Vec6 minimal_pose_error(const core::Pose& estimate, const core::Pose& truth) {
  Vec6 e;
  e << truth.t - estimate.t,
      core::rotation_vector(core::quat_multiply(core::quat_conjugate(estimate.q), truth.q));
  return e;
}

Mat6 minimal_pose_covariance(const Quat& q_hat, const Mat7& P_pose) {
  Mat4 L_conj;
  core::quat_multiply(core::quat_conjugate(q_hat), core::quat_identity(), nullptr, &L_conj);
  Eigen::Matrix<double, 6, 7> T = Eigen::Matrix<double, 6, 7>::Zero();
  T.topLeftCorner<3, 3>().setIdentity();
  T.bottomRightCorner<3, 4>() = 2.0 * L_conj.bottomRows<3>();
  return T * P_pose * T.transpose();
}

double pose_nees(const core::Pose& estimate, const Mat7& P_pose, const core::Pose& truth) {
  const Vec6 e = minimal_pose_error(estimate, truth);
  const Eigen::LLT<Mat6> llt(minimal_pose_covariance(estimate.q, P_pose));
  if (llt.info() != Eigen::Success) {
    return std::numeric_limits<double>::infinity();
  }
  return e.dot(llt.solve(e));
}

std::pair<double, double> average_chi_square_bounds(double dof, double count, double alpha) {
  return {core::chi_square_quantile(0.5 * alpha, dof * count) / count,
          core::chi_square_quantile(1.0 - 0.5 * alpha, dof * count) / count};
}

}  // namespace ekfslam::eval
