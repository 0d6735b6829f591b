#pragma once
// ekfslam::Slam: the estimators (vro, ekf, ekf-fr) for a driver that owns the camera. One
// call per frame with the caller's own buffers:
//
//   ekfslam::Slam slam(ekfslam::SlamConfig{}, camera);
//   const ekfslam::Result r = slam.process(timestamp, intensity, range);
//
// Frames, units and the covariance's coordinates: docs/library.md.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "ekfslam/api/image_view.hpp"
#include "ekfslam/api/result.hpp"
#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/config/config.hpp"

namespace ekfslam {

enum class Method {
  vro,     ///< dead reckoning with visual-range odometry
  ekf,     ///< EKF-SLAM fed by the odometry, never reset
  ekf_fr,  ///< EKF-SLAM with the consistency test and the filter reset
};

/// "vro", "ekf", "ekf-fr" (as `ekfslam run --method` spells them).
[[nodiscard]] const char* to_string(Method method);

/// The camera the frames come from.
struct Camera {
  /// Image size [px], focal lengths and principal point [px], Brown–Conrady distortion
  /// (OpenCV's k1, k2, p1, p2, k3).
  camera::CameraIntrinsics intrinsics;
  /// What a range pixel holds: the z coordinate (RGB-D depth) or the distance along the
  /// pixel's ray (time-of-flight cameras).
  camera::RangeType range_type = camera::RangeType::z_depth;
  /// For 16-bit range images: raw units per metre (1000 for millimetres, 5000 for TUM
  /// RGB-D); raw 0 and 65535 are invalid pixels.
  double range_units_per_metre = 1000.0;
};

struct SlamConfig {
  /// The parameters of every module: the defaults, set in code, or
  /// config::load_config("file.yaml") (the file `ekfslam run --config` reads; its dataset
  /// section is not used here).
  config::Config config;
  Method method = Method::ekf_fr;
  std::uint64_t seed = 0;  ///< seeds every random draw: same seed and frames, same poses
  /// The pose of the first frame; default: the identity turned by
  /// config.method.pipeline.mounting_tilt_deg about the camera's x axis.
  std::optional<Eigen::Isometry3d> T_world_cam0;
};

class Slam {
 public:
  /// Throws ConfigError for an invalid configuration, InputError for unusable intrinsics.
  Slam(const SlamConfig& config, const Camera& camera);
  ~Slam();
  Slam(Slam&&) noexcept;
  Slam& operator=(Slam&&) noexcept;

  /// Estimates the pose at the next frame. `intensity`: u8 (grey) or u16 (ToF amplitude);
  /// `range`: f32 metres or u16 raw (Camera::range_units_per_metre), 0 or NaN where
  /// invalid; `confidence` (optional): u8, u16 or f32, larger is better, the sensor's
  /// scale. Every image must have the camera's size. Throws InputError (naming the input)
  /// for a missing, wrongly sized or wrongly typed image and for a timestamp [s] that is not
  /// finite or not after the previous one; the estimator is unchanged then.
  [[nodiscard]] Result process(double timestamp, const ImageView& intensity, const ImageView& range,
                               const ImageView& confidence = {});

  /// The map after the last step (ekf, ekf-fr; empty for vro), in state order.
  [[nodiscard]] std::vector<MapFeature> map() const;

  [[nodiscard]] Method method() const;
  [[nodiscard]] const Camera& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ekfslam
