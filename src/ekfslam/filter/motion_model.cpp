#include "ekfslam/filter/motion_model.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::filter {

core::Pose propagate_pose(const core::Pose& T_world_prev, const core::Pose& T_prev_cur,
                          Mat7* J_next_pose, Mat7* J_next_delta) {
  Mat34 J_dr_q;  // ∂(R(q) Δr)/∂q
  Mat3 R;        // ∂(R(q) Δr)/∂Δr
  Mat4 J_q_q;    // ∂(q ⊗ Δq)/∂q
  Mat4 J_q_dq;   // ∂(q ⊗ Δq)/∂Δq
  core::Pose T_world_cur;
  T_world_cur.t = T_world_prev.t + core::rotate(T_world_prev.q, T_prev_cur.t, &J_dr_q, &R);
  T_world_cur.q = core::quat_multiply(T_world_prev.q, T_prev_cur.q, &J_q_q, &J_q_dq);

  if (J_next_pose) {
    // F = [ I  ∂(RΔr)/∂q ]
    //     [ 0  ∂(q⊗Δq)/∂q ]
    Mat7& F = *J_next_pose;
    F.setZero();
    F.topLeftCorner<3, 3>().setIdentity();
    F.topRightCorner<3, 4>() = J_dr_q;
    F.bottomRightCorner<4, 4>() = J_q_q;
  }
  if (J_next_delta) {
    // G = [ R(q)  0          ]
    //     [ 0     ∂(q⊗Δq)/∂Δq ]
    Mat7& G = *J_next_delta;
    G.setZero();
    G.topLeftCorner<3, 3>() = R;
    G.bottomRightCorner<4, 4>() = J_q_dq;
  }
  return T_world_cur;
}

}  // namespace ekfslam::filter
