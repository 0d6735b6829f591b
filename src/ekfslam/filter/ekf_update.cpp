#include "ekfslam/filter/ekf_update.hpp"

#include <Eigen/Cholesky>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ekfslam/filter/block_update.hpp"
#include "ekfslam/filter/observation_model.hpp"

namespace ekfslam::filter {
namespace {

/// The pieces every update shares: M = P Hᵀ (n × 2k), S = H M + R (2k × 2k) factorized,
/// ν (2k), and H by blocks.
struct Linearization {
  std::vector<ObservationBlock<2>> blocks;
  VecX innovation;
  MatX PHt;
  Eigen::LLT<MatX> S_llt;
};

UpdateResult linearize(const EkfState& state, std::span<const Observation> observations,
                       const camera::PinholeCamera& camera, const UpdateConfig& config,
                       Linearization& lin) {
  const Eigen::Index k2 = 2 * static_cast<Eigen::Index>(observations.size());
  const core::Pose T_world_cam = state.T_world_cam();
  lin.blocks.resize(observations.size());
  lin.innovation.resize(k2);
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const Observation& obs = observations[j];
    check_feature_index(state, obs.feature, "update");
    ObservationBlock<2>& b = lin.blocks[j];
    b.column = feature_offset(obs.feature);
    const std::optional<Vec2> h =
        observe_feature(camera, T_world_cam, state.x.segment<3>(b.column), &b.H_pose, &b.H_feature);
    if (!h) {
      return {UpdateStatus::not_projectable, j};
    }
    lin.innovation.segment<2>(2 * static_cast<Eigen::Index>(j)) = obs.pixel - *h;
  }

  lin.PHt = times_H_transpose<2>(state.P, lin.blocks);
  MatX S = H_times<2>(lin.blocks, lin.PHt);
  S.diagonal().array() += config.pixel_sigma_px * config.pixel_sigma_px;
  if (!S.allFinite()) {
    return {UpdateStatus::innovation_not_positive_definite, 0};
  }
  // Only the lower triangle is read; S is symmetric up to rounding.
  lin.S_llt.compute(S);
  if (lin.S_llt.info() != Eigen::Success) {
    return {UpdateStatus::innovation_not_positive_definite, 0};
  }
  return {};
}

}  // namespace

std::optional<PredictedObservation> predict_observation(const EkfState& state, std::size_t i,
                                                        const camera::PinholeCamera& camera,
                                                        const UpdateConfig& config) {
  check_feature_index(state, i, "predict_observation");
  ObservationBlock<2> b;
  b.column = feature_offset(i);
  const std::optional<Vec2> pixel = observe_feature(
      camera, state.T_world_cam(), state.x.segment<3>(b.column), &b.H_pose, &b.H_feature);
  if (!pixel) {
    return std::nullopt;
  }
  PredictedObservation prediction;
  prediction.pixel = *pixel;
  prediction.S = observation_covariance<2>(state.P, b);
  prediction.S.diagonal().array() += config.pixel_sigma_px * config.pixel_sigma_px;
  return prediction;
}

double normalized_innovation_squared(const Vec2& innovation, const Mat2& S) {
  const Eigen::LLT<Mat2> llt(S);
  if (llt.info() != Eigen::Success || !S.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  return innovation.dot(llt.solve(innovation));
}

UpdateResult update(EkfState& state, std::span<const Observation> observations,
                    const camera::PinholeCamera& camera, const UpdateConfig& config) {
  if (observations.empty()) {
    return {};
  }
  Linearization lin;
  if (const UpdateResult r = linearize(state, observations, camera, config, lin); !r.ok()) {
    return r;
  }
  const VecX R_diagonal =
      VecX::Constant(lin.innovation.size(), config.pixel_sigma_px * config.pixel_sigma_px);
  if (!joseph_update<2>(state, lin.blocks, lin.innovation, R_diagonal, lin.PHt, lin.S_llt)) {
    return {UpdateStatus::non_finite, 0};
  }
  return {};
}

UpdateResult mean_update(const EkfState& state, std::span<const Observation> observations,
                         const camera::PinholeCamera& camera, const UpdateConfig& config,
                         VecX& x_out) {
  x_out = state.x;
  if (observations.empty()) {
    return {};
  }
  Linearization lin;
  if (const UpdateResult r = linearize(state, observations, camera, config, lin); !r.ok()) {
    return r;
  }
  // x̂ = x + M S⁻¹ ν: no gain matrix needed.
  const VecX y = lin.S_llt.solve(lin.innovation);
  x_out.noalias() += lin.PHt * y;
  if (!x_out.allFinite()) {
    return {UpdateStatus::non_finite, 0};
  }
  const double norm = x_out.segment<4>(kQuatOffset).norm();
  if (norm <= 0.0) {
    return {UpdateStatus::non_finite, 0};
  }
  x_out.segment<4>(kQuatOffset) /= norm;
  return {};
}

}  // namespace ekfslam::filter
