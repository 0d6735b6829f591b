#include "ekfslam/filter/observation_model.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::filter {

Vec3 camera_frame_point(const core::Pose& T_world_cam, const Vec3& p_world_feature,
                        Mat37* J_pcam_pose, Mat3* J_pcam_feature) {
  if (J_pcam_pose == nullptr && J_pcam_feature == nullptr) {
    return core::rotate_inverse(T_world_cam.q, p_world_feature - T_world_cam.t);
  }
  Mat34 J_pcam_q;
  Mat3 Rt;  // ∂p_cam/∂f = R(q)ᵀ = −∂p_cam/∂r
  const Vec3 p_cam =
      core::rotate_inverse(T_world_cam.q, p_world_feature - T_world_cam.t, &J_pcam_q, &Rt);
  if (J_pcam_pose) {
    J_pcam_pose->leftCols<3>() = -Rt;
    J_pcam_pose->rightCols<4>() = J_pcam_q;
  }
  if (J_pcam_feature) {
    *J_pcam_feature = Rt;
  }
  return p_cam;
}

std::optional<Vec2> observe_feature(const camera::PinholeCamera& camera,
                                    const core::Pose& T_world_cam, const Vec3& p_world_feature,
                                    Mat27* J_z_pose, Mat23* J_z_feature) {
  const bool want_jacobians = J_z_pose != nullptr || J_z_feature != nullptr;
  Mat37 J_pcam_pose;
  Mat3 J_pcam_f;
  const Vec3 p_cam =
      camera_frame_point(T_world_cam, p_world_feature, want_jacobians ? &J_pcam_pose : nullptr,
                         want_jacobians ? &J_pcam_f : nullptr);
  Mat23 J_z_pcam;
  const std::optional<Vec2> pixel = camera.project(p_cam, want_jacobians ? &J_z_pcam : nullptr);
  if (!pixel || !want_jacobians) {
    return pixel;
  }
  if (J_z_pose) {
    *J_z_pose = J_z_pcam * J_pcam_pose;
  }
  if (J_z_feature) {
    *J_z_feature = J_z_pcam * J_pcam_f;
  }
  return pixel;
}

}  // namespace ekfslam::filter
