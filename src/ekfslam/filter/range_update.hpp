#pragma once
// Range re-observation of the tracked features — beyond the paper, off by default
// (`ekf.observe_range`).
//
// The paper observes a feature by its pixel only (SPEC §1, §4.B): the filter measures a
// feature's distance once, when it initializes the feature from the range image, while VRO
// measures every point's range again at every frame. With this update, the inliers of a step
// (after the partial updates of SPEC §4.D–E) are observed a second time, by the range of their
// keypoint's back-projected point in the current frame:
//
//   h_ρ(x) = |R(q)ᵀ (f − r)|,   S = H P Hᵀ + σ_ρ²,
//
// σ_ρ the keypoint point's σ along its ray (camera/point_noise.hpp). Each range is gated alone
// against the state after the pixel updates, ν² / S < χ²₁(gate_probability), so that a mixed
// pixel or misregistered depth is left out rather than averaged in; the ranges that pass update
// the state together (Joseph form, quaternion renormalized). The pixel NIS of SPEC §5's
// consistency test is not affected. The pixel and the range of a keypoint are treated as
// independent (their noise is: angular vs radial).

#include <cstddef>
#include <optional>
#include <span>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/filter/ekf_update.hpp"

namespace ekfslam::filter {

using Mat17 = Eigen::Matrix<double, 1, 7>;
using Mat13 = Eigen::Matrix<double, 1, 3>;

/// ρ = |R(q)ᵀ (f − r)|, the distance of the feature from the camera centre, with
/// J_range_pose = ∂ρ/∂[r; q] (1×7) and J_range_feature = ∂ρ/∂f (1×3). std::nullopt when the
/// feature is at the camera centre (ρ = 0 has no direction).
std::optional<double> observe_range(const core::Pose& T_world_cam, const Vec3& p_world_feature,
                                    Mat17* J_range_pose = nullptr,
                                    Mat13* J_range_feature = nullptr);

/// A range measurement of feature `feature` (an index into the state's features).
struct RangeObservation {
  std::size_t feature = 0;
  double range_m = 0.0;  ///< ρ measured: the norm of the keypoint's camera-frame point
  double sigma_m = 0.0;  ///< its σ (> 0)
};

/// The measurement of a keypoint's point p_cam (camera frame) with covariance Σ:
/// ρ = |p_cam|, σ² = dᵀ Σ d with d = p_cam / ρ. std::nullopt when p_cam is not a valid point
/// (zero, not finite) or σ is not positive.
std::optional<RangeObservation> range_of_point(std::size_t feature, const Vec3& p_cam,
                                               const Mat3& p_cam_covariance);

struct RangeUpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  std::size_t used = 0;      ///< ranges that passed the gate and updated the state
  std::size_t rejected = 0;  ///< ranges outside the gate (or of a feature at the camera centre)
  double nis_sum = 0.0;  ///< Σ ν²/S_i of the ranges used (each ~χ²₁ truncated by the gate)
  bool ok() const { return status == UpdateStatus::ok; }
};

/// The gated range update above. Nothing passing the gate is a no-op. On failure
/// (innovation_not_positive_definite, non_finite) the state is left unchanged. Throws
/// std::invalid_argument for a feature index out of range or a gate probability not in (0, 1).
RangeUpdateResult range_update(EkfState& state, std::span<const RangeObservation> observations,
                               double gate_probability);

}  // namespace ekfslam::filter
