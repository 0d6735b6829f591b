#pragma once
// The camera in the state's fixed reference, with its covariance: what a process has
// estimated of where the camera is relative to where the process started.

#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

struct PoseWithCovariance {
  core::Pose T;
  Mat7 P = Mat7::Zero();  ///< over [r, q]
};

/// A world-frame state: the pose and its block of P (the reference is the world). A
/// robocentric state (ekf_state.hpp): T_start_cam = o ⊕ (r, q) and J P_[pose, o] Jᵀ with
/// J = [G, F], the motion model's Jacobians of o ⊕ (r, q) by (r, q) and by o
/// (docs/filter_math.md).
PoseWithCovariance camera_in_reference(const EkfState& state);

}  // namespace ekfslam::filter
