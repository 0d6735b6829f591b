#include "ekfslam/eval/pose_nees.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "ekfslam/core/chi_square.hpp"

namespace ekfslam::eval {

double pose_nees(const core::Pose& estimate, const Mat7& P_pose, const core::Pose& truth) {
  const Vec6 e = core::minimal_pose_error(estimate, truth);
  const Eigen::LLT<Mat6> llt(core::minimal_pose_covariance(estimate.q, P_pose));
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
