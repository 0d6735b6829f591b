#pragma once
// Motion model of SPEC §2 / §4.B (dead reckoning with the VRO pose change), pure.
//
//   x_s = [r; q] = T_world_cam at k−1,  u = [Δr; Δq] = T_cam(k−1)_cam(k)
//   r' = r + R(q) Δr,   q' = q ⊗ Δq        (no renormalization: the update does it)

#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

/// T_world_cam at k from T_world_cam at k−1 and the pose change u = T_prev_cur, with
/// F = J_next_pose = ∂x_s'/∂x_s (7×7) and G = J_next_delta = ∂x_s'/∂u (7×7).
core::Pose propagate_pose(const core::Pose& T_world_prev, const core::Pose& T_prev_cur,
                          Mat7* J_next_pose = nullptr, Mat7* J_next_delta = nullptr);

}  // namespace ekfslam::filter
