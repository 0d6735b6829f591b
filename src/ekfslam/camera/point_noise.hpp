#pragma once
// The measurement noise of a back-projected 3-D point (SPEC §6 [choice]): pixel noise on
// (u, v) and range noise σ_range = base + ratio · range, propagated through the
// back-projection Jacobian:
//
//   Σ_pcam = J_pcam_uvr diag(σ_px², σ_px², σ_range²) J_pcam_uvrᵀ
//
// Used by VRO (anisotropic point weights) and by the filter (landmark initialization).

#include <optional>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::camera {

/// Measurement noise of a back-projected point (SPEC §4.B, §6 [choices]).
struct PointNoiseConfig {
  double pixel_sigma_px = 1.0;       ///< σ of u and v
  double range_sigma_base_m = 0.01;  ///< σ_range = base + ratio · range
  double range_sigma_ratio = 0.005;
};

/// σ_range at a given range [m].
double range_sigma_m(double range_m, const PointNoiseConfig& config);

/// A camera-frame point and its 3×3 measurement covariance.
struct CameraPoint {
  Vec3 p_cam = Vec3::Zero();
  Mat3 covariance = Mat3::Zero();
};

/// Back-projects a pixel at a measured range (radial or z depth) and propagates the pixel and
/// range noise through back_project's Jacobian. std::nullopt when back_project fails.
std::optional<CameraPoint> camera_point_from_pixel(const PinholeCamera& camera, const Vec2& pixel,
                                                   double range, RangeType range_type,
                                                   const PointNoiseConfig& config);

/// A point the sensor gives directly (SR4000): kept as it is, with the covariance of the same
/// noise model along the back-projection Jacobian evaluated at the point's own pixel and range
/// (|p| for radial, z for z depth). std::nullopt when the point does not project.
std::optional<CameraPoint> camera_point_from_sensor(const PinholeCamera& camera, const Vec3& p_cam,
                                                    RangeType range_type,
                                                    const PointNoiseConfig& config);

}  // namespace ekfslam::camera
