#include "ekfslam/filter/observation_model.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::filter {

std::optional<Vec2> observe_feature(const camera::PinholeCamera& camera,
                                    const core::Pose& T_world_cam, const Vec3& p_world_feature,
                                    Mat27* J_z_pose, Mat23* J_z_feature) {
  const bool want_jacobians = J_z_pose != nullptr || J_z_feature != nullptr;
  Mat34 J_pcam_q;  // ∂p_cam/∂q
  Mat3 Rt;         // ∂p_cam/∂f = R(q)ᵀ = −∂p_cam/∂r
  const Vec3 p_cam =
      core::rotate_inverse(T_world_cam.q, p_world_feature - T_world_cam.t,
                           want_jacobians ? &J_pcam_q : nullptr, want_jacobians ? &Rt : nullptr);
  Mat23 J_z_pcam;
  const std::optional<Vec2> pixel = camera.project(p_cam, want_jacobians ? &J_z_pcam : nullptr);
  if (!pixel || !want_jacobians) {
    return pixel;
  }
  const Mat23 J_z_f = J_z_pcam * Rt;
  if (J_z_pose) {
    J_z_pose->leftCols<3>() = -J_z_f;
    J_z_pose->rightCols<4>() = J_z_pcam * J_pcam_q;
  }
  if (J_z_feature) {
    *J_z_feature = J_z_f;
  }
  return pixel;
}

}  // namespace ekfslam::filter
