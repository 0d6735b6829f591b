#pragma once
// EKF observation prediction and updates with 2-D feature observations
// (SPEC §4.B search regions, §4.C RANSAC hypotheses, §4.D–E partial updates).
//
// H has non-zero entries only in the pose columns and the observed feature's columns; every
// product with H here is taken block-wise, never with a dense H. S is factorized (LLT),
// never inverted; P is updated in Joseph form, symmetrized, and the quaternion renormalized.
// [extension] With UpdateConfig::max_iterations > 1 the update is an iterated (Gauss–Newton)
// EKF update (docs/filter_math.md, "Iterated update").

#include <cstddef>
#include <optional>
#include <span>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

struct UpdateConfig {
  double pixel_sigma_px = 1.0;  ///< SPEC §4.B: R = σ² I per observation
  /// [extension] Linearizations per update (ekf.update_iterations): 1 is the EKF update of
  /// SPEC §4.D–E; N > 1 relinearizes the observations at the iterated mean up to N times
  /// (Gauss–Newton on the MAP cost, docs/filter_math.md). mean_update() ignores it.
  std::size_t max_iterations = 1;
  /// [extension] The iteration stops early once a step moves no entry of x by more than this
  /// many of its prior standard deviations, max_j |Δx_j| / √P_jj (ekf.update_step_tolerance;
  /// with 0 only an exact fixed point stops early). Unused when max_iterations is 1.
  double step_tolerance = 1e-3;
};

/// A pixel measurement of feature `feature` (an index into the state's features).
struct Observation {
  std::size_t feature = 0;
  Vec2 pixel = Vec2::Zero();
};

/// ĥ_i and S_i = H_i P H_iᵀ + R (2×2) of one feature: the search ellipse of SPEC §4.B.
struct PredictedObservation {
  Vec2 pixel = Vec2::Zero();
  Mat2 S = Mat2::Identity();
};

/// The prediction of feature i from the pose block, f_i's block and their cross-covariance
/// only (O(1) in the map size). std::nullopt when f_i does not project; the pixel may lie
/// outside the image (check camera.in_image()). Throws std::invalid_argument if i is out of
/// range.
std::optional<PredictedObservation> predict_observation(const EkfState& state, std::size_t i,
                                                        const camera::PinholeCamera& camera,
                                                        const UpdateConfig& config);

/// νᵀ S⁻¹ ν by a Cholesky solve; +∞ when S is not positive definite.
double normalized_innovation_squared(const Vec2& innovation, const Mat2& S);

enum class UpdateStatus {
  ok,
  not_projectable,                   ///< an observed feature does not project at the prior
  innovation_not_positive_definite,  ///< S failed its Cholesky factorization (or not finite)
  non_finite,                        ///< the result was not finite
};

/// Why an iterated update stopped (UpdateConfig::max_iterations > 1).
enum class IterationStop {
  max_iterations,    ///< it used all max_iterations linearizations (always so for 1)
  converged,         ///< the last step was within UpdateConfig::step_tolerance
  not_linearizable,  ///< an observed feature did not project at the next iterate (or its S
                     ///< failed): the update of the last iterate that linearized was applied
};

/// The outcome of an update. On any failure the state is left unchanged.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  std::size_t observation = 0;  ///< for not_projectable: the offending entry of observations
  /// update(): the linearizations the applied update used (1 for the EKF update; 0 for an
  /// empty set or a failure), why the iteration stopped, and the size of its last step in
  /// prior standard deviations (see UpdateConfig::step_tolerance; 0 when max_iterations is 1).
  std::size_t iterations = 0;
  IterationStop stop = IterationStop::max_iterations;
  double last_step = 0.0;
  bool ok() const { return status == UpdateStatus::ok; }
};

/// EKF update with the stacked observations: ν = z − h(x), S = H P Hᵀ + σ² I,
/// K = P Hᵀ S⁻¹ (Cholesky solve), x ← x + K ν, P ← (I − KH) P (I − KH)ᵀ + K R Kᵀ,
/// symmetrized, then normalize_quaternion(). An empty set is a no-op. Throws
/// std::invalid_argument for a feature index out of range or max_iterations 0 (caller bugs).
///
/// With config.max_iterations = N > 1, the iterated EKF update: for i = 0 … N−1, H_i and
/// h(x_i) at x_i (x_0 the prior mean), K_i = P H_iᵀ (H_i P H_iᵀ + R)⁻¹,
/// x_{i+1} = x_0 + K_i (z − h(x_i) − H_i (x_0 − x_i)), stopping early at a step within
/// config.step_tolerance; then the update above with the last K_i, H_i and that
/// pseudo-innovation, from the prior (x_0, P). The iterates keep the un-normalized 7-D
/// parametrization (docs/filter_math.md, "Iterated update"). A failure at the prior fails as
/// above; an iterate x_i (i ≥ 1) that cannot be linearized ends the iteration with the update
/// from x_{i−1}, exactly the result with max_iterations = i (IterationStop::not_linearizable).
/// N = 1 is the EKF update bit for bit.
UpdateResult update(EkfState& state, std::span<const Observation> observations,
                    const camera::PinholeCamera& camera, const UpdateConfig& config);

/// The mean of that update only, x̂ = x + K ν, written to x_out (resized to the state's
/// dimension; reuse it across calls to avoid reallocating); the quaternion of x_out is
/// renormalized, P is not touched (SPEC §4.C hypotheses). On failure x_out is unspecified.
UpdateResult mean_update(const EkfState& state, std::span<const Observation> observations,
                         const camera::PinholeCamera& camera, const UpdateConfig& config,
                         VecX& x_out);

}  // namespace ekfslam::filter
