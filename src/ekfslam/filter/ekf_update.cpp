#include "ekfslam/filter/ekf_update.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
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

/// The linearization at x (the state's mean, or an iterate of the iterated update) with the
/// state's P.
UpdateResult linearize(const EkfState& state, const VecX& x,
                       std::span<const Observation> observations,
                       const camera::PinholeCamera& camera, const UpdateConfig& config,
                       Linearization& lin) {
  const Eigen::Index k2 = 2 * static_cast<Eigen::Index>(observations.size());
  const core::Pose T_world_cam = pose_of(x);
  lin.blocks.resize(observations.size());
  lin.innovation.resize(k2);
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const Observation& obs = observations[j];
    check_feature_index(state, obs.feature, "update");
    ObservationBlock<2>& b = lin.blocks[j];
    b.column = feature_offset(obs.feature);
    const std::optional<Vec2> h =
        observe_feature(camera, T_world_cam, x.segment<3>(b.column), &b.H_pose, &b.H_feature);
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

/// 1/√P_jj, or 0 where P_jj ≤ 0 (such an entry does not move: its row of P H_iᵀ is 0).
VecX inverse_prior_sigma(const MatX& P) {
  return P.diagonal().unaryExpr([](double v) { return v > 0.0 ? 1.0 / std::sqrt(v) : 0.0; });
}

/// The iterated update's Gauss–Newton iterations (docs/filter_math.md, "Iterated update").
/// On entry lin is the linearization at the prior x_0 = state.x; on return it is the last
/// one, with its innovation replaced by the pseudo-innovation z − h(x_i) − H_i (x_0 − x_i),
/// so that joseph_update() from the prior gives x_{i+1} = x_0 + K_i · that and P with K_i,
/// H_i. The state is not touched. false when an iterate is not finite.
bool iterate(const EkfState& state, std::span<const Observation> observations,
             const camera::PinholeCamera& camera, const UpdateConfig& config, Linearization& lin,
             UpdateResult& result) {
  const VecX& x0 = state.x;
  const VecX sigma_inv = inverse_prior_sigma(state.P);
  VecX x_i = x0;
  VecX x_next;
  Linearization next;
  for (;;) {
    // x_{i+1} = x_0 + M_i S_i⁻¹ ν̃_i (no gain matrix; O(n k)). No renormalization: see the
    // docs, the iterates stay in the prior's 7-D parametrization.
    x_next = x0;
    x_next.noalias() += lin.PHt * lin.S_llt.solve(lin.innovation);
    if (!x_next.allFinite()) {
      return false;
    }
    result.last_step = (x_next - x_i).cwiseAbs().cwiseProduct(sigma_inv).maxCoeff();
    if (result.last_step <= config.step_tolerance) {
      result.stop = IterationStop::converged;
      return true;
    }
    if (result.iterations >= config.max_iterations) {
      result.stop = IterationStop::max_iterations;
      return true;
    }
    if (!linearize(state, x_next, observations, camera, config, next).ok()) {
      result.stop = IterationStop::not_linearizable;
      return true;
    }
    // ν̃ = z − h(x_{i+1}) − H (x_0 − x_{i+1}), H by blocks: O(k).
    for (std::size_t j = 0; j < next.blocks.size(); ++j) {
      const ObservationBlock<2>& b = next.blocks[j];
      next.innovation.segment<2>(2 * static_cast<Eigen::Index>(j)).noalias() +=
          b.H_pose * (x_next.head<kPoseSize>() - x0.head<kPoseSize>()) +
          b.H_feature *
              (x_next.segment<kFeatureSize>(b.column) - x0.segment<kFeatureSize>(b.column));
    }
    std::swap(lin, next);
    x_i.swap(x_next);
    ++result.iterations;
  }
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
  if (config.max_iterations < 1) {
    throw std::invalid_argument("update: max_iterations must be at least 1");
  }
  if (observations.empty()) {
    return {};
  }
  Linearization lin;
  if (const UpdateResult r = linearize(state, state.x, observations, camera, config, lin);
      !r.ok()) {
    return r;
  }
  UpdateResult result;
  result.iterations = 1;
  if (config.max_iterations > 1 && !iterate(state, observations, camera, config, lin, result)) {
    return {UpdateStatus::non_finite, 0};
  }
  const VecX R_diagonal =
      VecX::Constant(lin.innovation.size(), config.pixel_sigma_px * config.pixel_sigma_px);
  if (!joseph_update<2>(state, lin.blocks, lin.innovation, R_diagonal, lin.PHt, lin.S_llt)) {
    return {UpdateStatus::non_finite, 0};
  }
  return result;
}

UpdateResult mean_update(const EkfState& state, std::span<const Observation> observations,
                         const camera::PinholeCamera& camera, const UpdateConfig& config,
                         VecX& x_out) {
  x_out = state.x;
  if (observations.empty()) {
    return {};
  }
  Linearization lin;
  if (const UpdateResult r = linearize(state, state.x, observations, camera, config, lin);
      !r.ok()) {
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
