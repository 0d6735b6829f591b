#pragma once
// Feature initialization (SPEC §6), pure: the world point of a camera-frame point (whose
// measurement covariance camera/point_noise.hpp gives) with the Jacobians add_feature()
// needs:  f = r + R(q) p_cam.

#include "ekfslam/camera/point_noise.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

/// f = r + R(q) p_cam, with J_f_pose = ∂f/∂[r; q] (3×7) and J_f_pcam = ∂f/∂p_cam (3×3).
Vec3 feature_from_camera_point(const core::Pose& T_world_cam, const Vec3& p_cam,
                               Mat37* J_f_pose = nullptr, Mat3* J_f_pcam = nullptr);

}  // namespace ekfslam::filter
