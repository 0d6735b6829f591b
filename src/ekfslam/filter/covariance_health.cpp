#include "ekfslam/filter/covariance_health.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ekfslam/filter/state_operations.hpp"

namespace ekfslam::filter {
namespace {

double relative_asymmetry(const MatX& P) {
  double asymmetry = 0.0;
  for (Eigen::Index c = 0; c < P.cols(); ++c) {
    for (Eigen::Index r = c + 1; r < P.rows(); ++r) {
      asymmetry = std::max(asymmetry, std::abs(P(r, c) - P(c, r)));
    }
  }
  if (asymmetry == 0.0) {
    return 0.0;
  }
  const double scale = P.diagonal().cwiseAbs().maxCoeff();
  return scale > 0.0 ? asymmetry / scale : std::numeric_limits<double>::infinity();
}

}  // namespace

CovarianceHealth check_covariance(EkfState& state, const CovarianceHealthConfig& config) {
  CovarianceHealth health;
  MatX& P = state.P;
  const Eigen::Index n = state.expected_dimension();
  if (state.x.size() != n || P.rows() != n || P.cols() != n) {
    health.issue = CovarianceIssue::wrong_size;
    return health;
  }
  if (!P.allFinite() || !state.x.allFinite()) {
    health.issue = CovarianceIssue::non_finite;
    return health;
  }
  health.asymmetry = relative_asymmetry(P);
  if (health.asymmetry > config.max_repairable_asymmetry) {
    health.issue = CovarianceIssue::asymmetric;
    return health;
  }
  if (health.asymmetry > 0.0) {
    symmetrize(P);
    health.symmetrized = true;
  }

  const Quat q = state.x.segment<4>(kQuatOffset);
  const double q_norm = q.norm();
  if (q_norm == 0.0) {
    health.issue = CovarianceIssue::not_positive_definite;
    return health;
  }
  const Quat q_hat = q / q_norm;
  const double s =
      std::max(P.block<4, 4>(kQuatOffset, kQuatOffset).trace(), std::numeric_limits<double>::min());
  // The pose and the map: a robocentric state's origin block is never observed (it starts
  // exact, i.e. singular) and is left out.
  MatX P_test = P.topLeftCorner(state.origin_offset(), state.origin_offset());
  P_test.block<4, 4>(kQuatOffset, kQuatOffset) += s * q_hat * q_hat.transpose();
  const Eigen::LLT<MatX> llt(P_test);
  if (llt.info() != Eigen::Success) {
    health.issue = CovarianceIssue::not_positive_definite;
  }
  return health;
}

}  // namespace ekfslam::filter
