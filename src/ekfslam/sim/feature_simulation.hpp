#pragma once
// The feature-level simulation: what a 3-D camera's feature extraction would deliver, without
// rendering images or running SIFT. World landmarks are 3-D points, each with a fixed random
// descriptor, so descriptor matching associates perfectly; a known smooth 6-DOF trajectory
// drives an SR4000-like camera (176×144, fx ≈ 220) past them; per frame every landmark in
// view gives a keypoint at its projection plus N(0, σ_px²) pixel noise, whose 3-D point is the
// back-projection of that pixel at the true radial range plus N(0, σ_range²) range noise —
// the noise model the filter is told (camera/point_noise.hpp), with its covariance.
//
// Used by the Monte-Carlo consistency study (benchmark/consistency_study.hpp), where the
// truth is known and the frames are fast enough for many runs.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/camera/point_noise.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/features.hpp"

namespace ekfslam::sim {

/// The scene and trajectory. The robot drives a circle on level ground (world X right,
/// Y down, Z forward at k = 0, the camera at the origin looking along +Z), turning right,
/// with a small vertical, pitch and roll wobble; the landmarks fill a cylinder around the
/// circle's centre between heights low_m and high_m (world y, Y down).
struct FeatureSceneConfig {
  std::size_t landmarks = 2000;
  double circle_radius_m = 3.0;   ///< radius of the driven circle
  double scene_radius_m = 8.0;    ///< landmarks lie within this distance of its centre
  double scene_top_m = -1.5;      ///< world y of the highest landmarks (Y down)
  double scene_bottom_m = 1.0;    ///< world y of the lowest landmarks
  double step_m = 0.03;           ///< distance driven per frame (0.3 m/s at 10 frames/s)
  double frame_period_s = 0.1;    ///< timestamps k · period
  double wobble_height_m = 0.02;  ///< amplitude of the vertical wobble
  double wobble_pitch_rad = 0.015;
  double wobble_roll_rad = 0.01;
  double min_range_m = 0.5;  ///< landmarks nearer or farther than these are not seen
  double max_range_m = 7.0;  ///< (the SR4000 reaches 10 m; its texture fades before)
  std::size_t descriptor_dimension = 128;
  double descriptor_norm = 512.0;    ///< rows scaled as OpenCV's SIFT descriptors
  std::uint64_t scene_seed = 20240;  ///< landmarks and descriptors (the noise is per run)
  /// The keypoints' noise: pixel σ and radial range σ = base + ratio · range.
  camera::PointNoiseConfig noise;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const FeatureSceneConfig& config);

/// The fixed part of the simulation: camera, landmarks and their descriptors.
class FeatureScene {
 public:
  /// Draws the landmarks and descriptors from config.scene_seed (validates the config).
  explicit FeatureScene(const FeatureSceneConfig& config);

  const FeatureSceneConfig& config() const { return config_; }
  const camera::PinholeCamera& camera() const { return camera_; }
  const std::vector<Vec3>& landmarks() const { return p_world_landmarks_; }
  /// Row j describes landmark j (float_l2, unit vectors times config.descriptor_norm).
  const frontend::Descriptors& descriptors() const { return descriptors_; }

  /// T_world_cam of frame k (k = 0 is the identity).
  core::Pose true_pose(std::size_t k) const;
  /// The timestamp of frame k [s].
  double timestamp(std::size_t k) const;

  /// The features frame k gives: one keypoint per landmark in view (in front of the camera,
  /// range within [min_range_m, max_range_m], noisy pixel inside the image), in landmark
  /// order, with the landmark's descriptor. Every draw comes from `rng`.
  frontend::FrameFeatures observe(std::size_t k, core::RandomSource& rng) const;

  /// The indices of the landmarks frame k would see without noise (for tests).
  std::vector<std::size_t> visible_landmarks(std::size_t k) const;

 private:
  /// Landmark j seen from T_cam_world: its range and exact projection, when it is in front
  /// of the camera within [min_range_m, max_range_m] and projects.
  struct LandmarkView {
    double range = 0.0;
    Vec2 pixel;
  };
  std::optional<LandmarkView> view(std::size_t j, const core::Pose& T_cam_world) const;

  FeatureSceneConfig config_;
  camera::PinholeCamera camera_;
  std::vector<Vec3> p_world_landmarks_;
  frontend::Descriptors descriptors_;
};

}  // namespace ekfslam::sim
