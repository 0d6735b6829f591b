#pragma once
// The keypoints' drift along a track — beyond the paper, off by default
// (`ekf.landmark_drift_px`, docs/filter_math.md "Landmark drift").
//
// SPEC §1 treats a feature as a fixed world point observed with independent pixel noise at
// every step. A keypoint re-detected frame after frame does not stay on one point: its
// position wanders with the viewpoint (scale, perspective, the sampling of the patch), so
// the errors of one feature's observations are correlated along its track and the EKF,
// which averages them as independent, gains information no measurement gave it. The model
// here lets every feature random-walk: before each prediction, feature f_i's covariance
// grows by the displacement of a keypoint drift of σ_d pixels (each image axis,
// independent) seen from the camera at k−1, at the feature's depth z there:
//
//   P_ii ← P_ii + R C Rᵀ,   C = diag((σ_d z / f_x)², (σ_d z / f_y)², 0)
//
// with R the camera's rotation and C in its frame (the fronto-parallel plane at depth z).
// Projected into that camera the feature's predicted pixel spreads by exactly σ_d² on each
// axis. Only the features' own blocks change: the walk is independent of the state.

#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

/// Adds one step of drift of `sigma_px` pixels to every feature of `state`, seen from the
/// camera T_world_cam with focal lengths fx, fy (pixels). Features not in front of the
/// camera (z ≤ 1e-9) are left alone. sigma_px 0 leaves the state unchanged.
void add_landmark_drift(EkfState& state, const core::Pose& T_world_cam, double sigma_px, double fx,
                        double fy);

}  // namespace ekfslam::filter
