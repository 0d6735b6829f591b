#pragma once
// The terrain map (SPEC §10, the paper's Fig. 4–5): the back-projected points of the frames
// placed with the run's poses and downsampled to one point per voxel. Memory is bounded: a
// hash of voxels (about 64 bytes each) that stops growing at max_voxels.

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::viz {

struct VoxelMapConfig {
  double voxel_size_m = 0.05;
  /// Points farther than this from the camera are left out; 0 = no limit.
  double max_range_m = 8.0;
  /// Every pixel_step-th pixel of every pixel_step-th row; 0 = auto, ⌈width / 320⌉ (every
  /// pixel of a 176×144 SR4000 frame, every second of a 640×480 one).
  int pixel_step = 0;
  /// Pixels below this · the frame's largest confidence are left out (as SPEC §2.2 does for
  /// keypoints); frames without confidence keep every valid pixel.
  double min_confidence_ratio = 0.5;
  /// The map stops growing here; later points in new voxels are counted as dropped.
  std::size_t max_voxels = 4'000'000;
};

/// Throws ConfigError naming the field when a value is out of range.
void validate(const VoxelMapConfig& config);

/// A map point: a voxel's mean position and mean intensity (0–255).
struct MapPoint {
  Vec3 p_world = Vec3::Zero();
  std::uint8_t intensity = 0;
};

class VoxelMap {
 public:
  /// `intensity` maps 16-bit intensity images to 8-bit (the run's features.intensity).
  /// Throws ConfigError for an invalid config.
  explicit VoxelMap(const VoxelMapConfig& config, const frontend::IntensityMapping& intensity = {});

  /// Adds the frame's valid pixels: the sensor's own points when the frame has them, else
  /// the camera model's back-projection of the range; placed at T_world_cam. Throws
  /// InputError when the frame's images are missing or of the wrong type or size.
  void add_frame(const io::Frame& frame, const core::Pose& T_world_cam);
  /// Adds one world point with its intensity.
  void add_point(const Vec3& p_world, std::uint8_t intensity);

  std::size_t voxel_count() const { return voxels_.size(); }
  std::size_t points_added() const { return points_added_; }
  /// Points that fell into a new voxel once the map was full, or outside the voxel grid.
  std::size_t points_dropped() const { return points_dropped_; }
  const VoxelMapConfig& config() const { return config_; }

  /// One point per voxel (the mean of the points in it), sorted by voxel.
  std::vector<MapPoint> points() const;

 private:
  struct Voxel {
    Vec3 sum = Vec3::Zero();
    std::uint64_t intensity_sum = 0;
    std::uint32_t count = 0;
  };
  /// Per pixel, the point at unit range (z = 1 for z depth, |p| = 1 for radial).
  const cv::Mat& rays_for(const camera::PinholeCamera& camera, camera::RangeType range_type);

  VoxelMapConfig config_;
  frontend::IntensityMapping intensity_;
  std::unordered_map<std::uint64_t, Voxel> voxels_;
  std::size_t points_added_ = 0;
  std::size_t points_dropped_ = 0;
  // The ray table of the last camera seen.
  cv::Mat rays_;
  camera::CameraIntrinsics rays_intrinsics_;
  camera::RangeType rays_range_type_ = camera::RangeType::z_depth;
};

}  // namespace ekfslam::viz
