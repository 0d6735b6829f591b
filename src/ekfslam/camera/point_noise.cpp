#include "ekfslam/camera/point_noise.hpp"

namespace ekfslam::camera {
namespace {

std::optional<CameraPoint> with_covariance(const PinholeCamera& camera, const Vec2& pixel,
                                           double range, RangeType range_type,
                                           const PointNoiseConfig& config) {
  Mat3 J_pcam_uvr;
  const std::optional<Vec3> p_cam = camera.back_project(pixel, range, range_type, &J_pcam_uvr);
  if (!p_cam) {
    return std::nullopt;
  }
  const double s_px = config.pixel_sigma_px;
  const double s_range = range_sigma_m(range, config);
  const Vec3 variances(s_px * s_px, s_px * s_px, s_range * s_range);
  CameraPoint point;
  point.p_cam = *p_cam;
  point.covariance = J_pcam_uvr * variances.asDiagonal() * J_pcam_uvr.transpose();
  return point;
}

}  // namespace

double range_sigma_m(double range_m, const PointNoiseConfig& config) {
  return config.range_sigma_base_m + config.range_sigma_ratio * range_m;
}

std::optional<CameraPoint> camera_point_from_pixel(const PinholeCamera& camera, const Vec2& pixel,
                                                   double range, RangeType range_type,
                                                   const PointNoiseConfig& config) {
  return with_covariance(camera, pixel, range, range_type, config);
}

std::optional<CameraPoint> camera_point_from_sensor(const PinholeCamera& camera, const Vec3& p_cam,
                                                    RangeType range_type,
                                                    const PointNoiseConfig& config) {
  const std::optional<Vec2> pixel = camera.project(p_cam);
  if (!pixel) {
    return std::nullopt;
  }
  const double range = range_type == RangeType::radial ? p_cam.norm() : p_cam.z();
  std::optional<CameraPoint> point = with_covariance(camera, *pixel, range, range_type, config);
  if (point) {
    point->p_cam = p_cam;  // the sensor's point, not its round trip through the model
  }
  return point;
}

}  // namespace ekfslam::camera
