#include "ekfslam/filter/feature_initialization.hpp"

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::filter {
Vec3 feature_from_camera_point(const core::Pose& T_world_cam, const Vec3& p_cam, Mat37* J_f_pose,
                               Mat3* J_f_pcam) {
  Mat34 J_f_q;
  const Vec3 p_world =
      T_world_cam.t + core::rotate(T_world_cam.q, p_cam, J_f_pose ? &J_f_q : nullptr, J_f_pcam);
  if (J_f_pose) {
    J_f_pose->leftCols<3>().setIdentity();
    J_f_pose->rightCols<4>() = J_f_q;
  }
  return p_world;
}

}  // namespace ekfslam::filter
