#pragma once
// Observation model of SPEC §4.B, pure: the pixel of a world point seen from the camera.
//
//   p_cam = R(q)ᵀ (f − r),   h = project(p_cam)

#include <optional>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

/// p_cam = R(q)ᵀ (f − r), with J_pcam_pose = ∂p_cam/∂[r; q] (3×7) and J_pcam_feature =
/// ∂p_cam/∂f = R(q)ᵀ (3×3): the chain every observation of a feature starts with.
Vec3 camera_frame_point(const core::Pose& T_world_cam, const Vec3& p_world_feature,
                        Mat37* J_pcam_pose = nullptr, Mat3* J_pcam_feature = nullptr);

/// h(T_world_cam, p_world_feature), with J_z_pose = ∂h/∂[r; q] (2×7) and
/// J_z_feature = ∂h/∂f (2×3). std::nullopt when the camera cannot project the point
/// (behind the camera or past the distortion fold); the pixel may lie outside the image.
std::optional<Vec2> observe_feature(const camera::PinholeCamera& camera,
                                    const core::Pose& T_world_cam, const Vec3& p_world_feature,
                                    Mat27* J_z_pose = nullptr, Mat23* J_z_feature = nullptr);

}  // namespace ekfslam::filter
