#include "ekfslam/loop/chain_covariance.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::loop {

ChainCovariance::ChainCovariance(const core::Pose& T_world_start) {
  last_.T_world = T_world_start;
}

void ChainCovariance::append(const core::Pose& T_world_next, const Mat6& C) {
  // u_k = M_k (τ_k, θ_k): b_k = Q_k τ_k + [p_{k+1}]× Q_{k+1} θ_k, g_k = Q_{k+1} θ_k.
  const Mat3 Q_next = T_world_next.rotation();
  Mat6 M = Mat6::Zero();
  M.topLeftCorner<3, 3>() = last_.T_world.rotation();
  M.topRightCorner<3, 3>() = core::skew(T_world_next.t) * Q_next;
  M.bottomRightCorner<3, 3>() = Q_next;
  const Mat6 U = M * C * M.transpose();
  last_.prefix += 0.5 * (U + U.transpose());
  last_.T_world = T_world_next;
}

Mat6 ChainCovariance::to_last(const Mark& i) const {
  Mat6 BA = Mat6::Zero();  // B A_j
  const Mat3 Q_i_T = i.T_world.rotation().transpose();
  BA.topLeftCorner<3, 3>() = Q_i_T;
  BA.topRightCorner<3, 3>() = -Q_i_T * core::skew(last_.T_world.t);
  BA.bottomRightCorner<3, 3>() = last_.T_world.rotation().transpose();
  const Mat6 C = BA * (last_.prefix - i.prefix) * BA.transpose();
  return 0.5 * (C + C.transpose());
}

}  // namespace ekfslam::loop
