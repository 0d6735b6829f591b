#pragma once
// EKF observation prediction and updates with 2-D feature observations
// (SPEC §4.B search regions, §4.C RANSAC hypotheses, §4.D–E partial updates).
//
// H has non-zero entries only in the pose columns and the observed feature's columns; every
// product with H here is taken block-wise, never with a dense H. S is factorized (LLT),
// never inverted; P is updated in Joseph form, symmetrized, and the quaternion renormalized.

#include <cstddef>
#include <optional>
#include <span>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

struct UpdateConfig {
  double pixel_sigma_px = 1.0;  ///< SPEC §4.B: R = σ² I per observation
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

/// The outcome of an update. On any failure the state is left unchanged.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  std::size_t observation = 0;  ///< for not_projectable: the offending entry of observations
  bool ok() const { return status == UpdateStatus::ok; }
};

/// EKF update with the stacked observations: ν = z − h(x), S = H P Hᵀ + σ² I,
/// K = P Hᵀ S⁻¹ (Cholesky solve), x ← x + K ν, P ← (I − KH) P (I − KH)ᵀ + K R Kᵀ,
/// symmetrized, then normalize_quaternion(). An empty set is a no-op. Throws
/// std::invalid_argument for a feature index out of range (a caller bug).
UpdateResult update(EkfState& state, std::span<const Observation> observations,
                    const camera::PinholeCamera& camera, const UpdateConfig& config);

/// The mean of that update only, x̂ = x + K ν, written to x_out (resized to the state's
/// dimension; reuse it across calls to avoid reallocating); the quaternion of x_out is
/// renormalized, P is not touched (SPEC §4.C hypotheses). On failure x_out is unspecified.
UpdateResult mean_update(const EkfState& state, std::span<const Observation> observations,
                         const camera::PinholeCamera& camera, const UpdateConfig& config,
                         VecX& x_out);

}  // namespace ekfslam::filter
