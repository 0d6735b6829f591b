#include "ekfslam/filter/range_update.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/filter/block_update.hpp"
#include "ekfslam/filter/observation_model.hpp"

namespace ekfslam::filter {

std::optional<double> observe_range(const core::Pose& T_world_cam, const Vec3& p_world_feature,
                                    Mat17* J_range_pose, Mat13* J_range_feature) {
  const bool want_jacobians = J_range_pose != nullptr || J_range_feature != nullptr;
  Mat37 J_pcam_pose;
  Mat3 J_pcam_f;
  const Vec3 p_cam =
      camera_frame_point(T_world_cam, p_world_feature, want_jacobians ? &J_pcam_pose : nullptr,
                         want_jacobians ? &J_pcam_f : nullptr);
  const double range = p_cam.norm();
  if (!(range > 0.0) || !std::isfinite(range)) {
    return std::nullopt;
  }
  const Mat13 J_range_pcam = p_cam.transpose() / range;
  if (J_range_pose) {
    *J_range_pose = J_range_pcam * J_pcam_pose;
  }
  if (J_range_feature) {
    *J_range_feature = J_range_pcam * J_pcam_f;
  }
  return range;
}

std::optional<RangeObservation> range_of_point(std::size_t feature, const Vec3& p_cam,
                                               const Mat3& p_cam_covariance) {
  const double range = p_cam.norm();
  if (!(range > 0.0) || !std::isfinite(range) || !p_cam_covariance.allFinite()) {
    return std::nullopt;
  }
  const Vec3 d = p_cam / range;
  const double variance = d.dot(p_cam_covariance * d);
  if (!(variance > 0.0)) {
    return std::nullopt;
  }
  return RangeObservation{feature, range, std::sqrt(variance)};
}

RangeUpdateResult range_update(EkfState& state, std::span<const RangeObservation> observations,
                               double gate_probability) {
  if (!(gate_probability > 0.0 && gate_probability < 1.0)) {
    throw std::invalid_argument("range_update: gate probability must be in (0, 1)");
  }
  const double gate = core::chi_square_quantile(gate_probability, 1.0);
  const core::Pose T_world_cam = state.T_world_cam();
  const MatX& P = state.P;
  RangeUpdateResult result;
  std::vector<ObservationBlock<1>> blocks;
  std::vector<double> innovations;
  std::vector<double> variances;
  for (const RangeObservation& obs : observations) {
    check_feature_index(state, obs.feature, "range_update");
    ObservationBlock<1> b;
    b.column = feature_offset(obs.feature);
    const std::optional<double> h =
        observe_range(T_world_cam, state.x.segment<3>(b.column), &b.H_pose, &b.H_feature);
    if (!h) {
      ++result.rejected;
      continue;
    }
    const double variance = obs.sigma_m * obs.sigma_m;
    const double S = observation_covariance<1>(P, b)(0, 0) + variance;
    const double nu = obs.range_m - *h;
    if (!(S > 0.0) || !(nu * nu < gate * S)) {
      ++result.rejected;
      continue;
    }
    result.nis_sum += nu * nu / S;
    blocks.push_back(b);
    innovations.push_back(nu);
    variances.push_back(variance);
  }
  if (blocks.empty()) {
    return result;
  }
  const Eigen::Index k = static_cast<Eigen::Index>(blocks.size());
  const VecX innovation = Eigen::Map<const VecX>(innovations.data(), k);
  const VecX R_diagonal = Eigen::Map<const VecX>(variances.data(), k);
  const MatX M = times_H_transpose<1>(P, blocks);
  MatX S = H_times<1>(blocks, M);
  S.diagonal() += R_diagonal;
  const Eigen::LLT<MatX> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    result.status = UpdateStatus::innovation_not_positive_definite;
    return result;
  }
  if (!joseph_update<1>(state, blocks, innovation, R_diagonal, M, S_llt)) {
    result.status = UpdateStatus::non_finite;
    return result;
  }
  result.used = blocks.size();
  return result;
}

}  // namespace ekfslam::filter
