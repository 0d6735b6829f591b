#pragma once
// A SwissRanger-class time-of-flight camera rendering a RayScene: amplitude (the intensity
// image), radial range and confidence per pixel, with the sensor's noise and its cheap
// systematic effects. Every number is a physical parameter of the sensor (docs/simulator.md).

#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/io/frame.hpp"
#include "ekfslam/sim/ray_scene.hpp"

namespace ekfslam::sim {

struct TofCameraConfig {
  /// SR4000: 176×144, field of view 43.6° × 34.6° (pinhole part), mild barrel distortion.
  camera::CameraIntrinsics intrinsics = default_intrinsics();
  double max_range_m = 10.0;  ///< non-ambiguity range: farther surfaces give no return
  /// Amplitude of a head-on albedo-1 surface at 1 m (16-bit scale, as the SR4000's).
  double amplitude_at_1m = 6000.0;
  double background = 150.0;    ///< ambient + dark level in amplitude units (shot noise)
  double amplitude_gain = 1.0;  ///< shot-noise gain: σ_A² = gain·(A + background) + read²
  double read_noise = 6.0;      ///< amplitude read-noise σ
  /// Range σ = range_noise_coefficient · sqrt(A + background) / A (phase shot noise):
  /// 1 cm for an albedo-0.5 floor at 1.5 m seen at 45°.
  double range_noise_coefficient = 0.29;
  double min_amplitude = 25.0;           ///< below it the pixel drops out (range 0, confidence 0)
  double blur_sigma_px = 0.7;            ///< optics: Gaussian blur of the amplitude image
  double mixed_pixel_jump_m = 0.1;       ///< a range step larger than this makes mixed pixels
  double mixed_pixel_probability = 0.5;  ///< of an edge pixel mixing its neighbour's range
  /// Confidence = min(1, sigma_full_confidence / σ_range): 1 for every pixel at least this
  /// good, falling as the noise grows.
  double sigma_full_confidence_m = 0.015;

  static camera::CameraIntrinsics default_intrinsics();
};

/// Checks every field; throws ConfigError naming the first bad one.
void validate(const TofCameraConfig& config);

/// `config` with its sensor noise `scale` times the SR4000-like default's σ (scale > 0): the
/// amplitude's shot noise (gain · scale²) and read noise (· scale), and the range's phase noise
/// (coefficient · scale, so that the confidence falls with it). For stress cases whose
/// keypoints and ranges are noisier than the defaults' (docs/simulator.md).
[[nodiscard]] TofCameraConfig with_sensor_noise_scaled(TofCameraConfig config, double scale);

class TofCamera {
 public:
  explicit TofCamera(const TofCameraConfig& config);

  /// The frame seen from `T_world_cam`: intensity CV_16UC1, range CV_32FC1 (radial, m, 0 where
  /// invalid), confidence CV_32FC1 (0 where invalid). `rng` draws all the sensor's noise.
  io::Frame render(const RayScene& scene, const core::Pose& T_world_cam, double timestamp,
                   core::RandomSource& rng) const;

  const camera::PinholeCamera& model() const { return camera_; }
  const TofCameraConfig& config() const { return config_; }

 private:
  TofCameraConfig config_;
  camera::PinholeCamera camera_;
  std::vector<Vec3> rays_cam_;  ///< unit ray per pixel (row-major), zero where none
  double pixel_angle_;          ///< angular size of one pixel [rad]
};

}  // namespace ekfslam::sim
