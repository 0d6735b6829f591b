#include "ekfslam/viz/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/frontend/usable_pixels.hpp"

namespace ekfslam::viz {
namespace {

// A voxel index per axis in [−2²⁰, 2²⁰): 21 bits each, packed in one 64-bit key
// (±52 km at 5 cm voxels).
constexpr std::int64_t kAxisOffset = std::int64_t{1} << 20;
constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << 21) - 1;

bool same_camera(const camera::CameraIntrinsics& a, const camera::CameraIntrinsics& b) {
  return std::tie(a.width, a.height, a.fx, a.fy, a.cx, a.cy, a.k1, a.k2, a.p1, a.p2, a.k3) ==
         std::tie(b.width, b.height, b.fx, b.fy, b.cx, b.cy, b.k1, b.k2, b.p1, b.p2, b.k3);
}

void check_image(const cv::Mat& image, int type, const char* name, const cv::Size& size,
                 bool optional) {
  if ((optional && image.empty()) || (image.type() == type && image.size() == size)) {
    return;
  }
  throw InputError(std::string("VoxelMap: the frame's ") + name + " must be " +
                   cv::typeToString(type) + " of the intensity image's size");
}

}  // namespace

void validate(const VoxelMapConfig& config) {
  require_config(config.voxel_size_m >= 1e-3 && config.voxel_size_m <= 10.0, "map.voxel_size_m",
                 "in [0.001, 10]", config.voxel_size_m);
  require_config(config.max_range_m >= 0.0, "map.max_range_m", ">= 0 (0 = no limit)",
                 config.max_range_m);
  require_config(config.pixel_step >= 0, "map.pixel_step", ">= 0 (0 = auto)", config.pixel_step);
  require_config(config.min_confidence_ratio >= 0.0 && config.min_confidence_ratio <= 1.0,
                 "map.min_confidence_ratio", "in [0, 1]", config.min_confidence_ratio);
  require_config(config.max_voxels > 0, "map.max_voxels", "> 0",
                 static_cast<double>(config.max_voxels));
}

VoxelMap::VoxelMap(const VoxelMapConfig& config, const frontend::IntensityMapping& intensity)
    : config_(config), intensity_(intensity) {
  validate(config_);
}

const cv::Mat& VoxelMap::rays_for(const camera::PinholeCamera& camera,
                                  camera::RangeType range_type) {
  if (!rays_.empty() && range_type == rays_range_type_ &&
      same_camera(camera.intrinsics(), rays_intrinsics_)) {
    return rays_;
  }
  rays_.create(camera.height(), camera.width(), CV_32FC3);
  for (int v = 0; v < rays_.rows; ++v) {
    auto* row = rays_.ptr<cv::Vec3f>(v);
    for (int u = 0; u < rays_.cols; ++u) {
      const auto p = camera.back_project(Vec2(u, v), 1.0, range_type);
      row[u] = p ? cv::Vec3f(static_cast<float>(p->x()), static_cast<float>(p->y()),
                             static_cast<float>(p->z()))
                 : cv::Vec3f(0.0f, 0.0f, 0.0f);
    }
  }
  rays_intrinsics_ = camera.intrinsics();
  rays_range_type_ = range_type;
  return rays_;
}

void VoxelMap::add_frame(const io::Frame& frame, const core::Pose& T_world_cam) {
  const cv::Size size = frame.intensity.size();
  if (frame.intensity.empty() || size != cv::Size(frame.camera.width(), frame.camera.height())) {
    throw InputError("VoxelMap: the frame's intensity image must have the camera's size");
  }
  check_image(frame.range, CV_32FC1, "range", size, false);
  check_image(frame.confidence, CV_32FC1, "confidence", size, true);
  check_image(frame.points, CV_32FC3, "points", size, true);

  const cv::Mat grey = frontend::to_detector_image(frame, intensity_);
  const cv::Mat usable = frontend::usable_pixel_mask(
      frame, frontend::confidence_threshold(frame, config_.min_confidence_ratio));
  const bool sensor_points = !frame.points.empty();
  const cv::Mat& rays = sensor_points ? frame.points : rays_for(frame.camera, frame.range_type);
  const int step =
      config_.pixel_step > 0 ? config_.pixel_step : std::max(1, (size.width + 319) / 320);
  const double max_range = config_.max_range_m > 0.0 ? config_.max_range_m : INFINITY;
  const Mat3 R = core::rotation_matrix(T_world_cam.q);

  for (int v = 0; v < size.height; v += step) {
    const auto* ok = usable.ptr<std::uint8_t>(v);
    const auto* range = frame.range.ptr<float>(v);
    const auto* ray = rays.ptr<cv::Vec3f>(v);
    const auto* intensity = grey.ptr<std::uint8_t>(v);
    for (int u = 0; u < size.width; u += step) {
      const cv::Vec3f& r = ray[u];
      const double scale = sensor_points ? 1.0 : range[u];
      const Vec3 p_cam = scale * Vec3(r[0], r[1], r[2]);
      if (ok[u] == 0 || r[2] <= 0.0f || !(p_cam.norm() <= max_range)) {
        continue;
      }
      add_point(R * p_cam + T_world_cam.t, intensity[u]);
    }
  }
}

void VoxelMap::add_point(const Vec3& p_world, std::uint8_t intensity) {
  const Vec3 index = (p_world / config_.voxel_size_m).array().floor();
  if (!index.allFinite() || index.cwiseAbs().maxCoeff() >= static_cast<double>(kAxisOffset)) {
    ++points_dropped_;
    return;
  }
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    key = (key << 21) |
          (static_cast<std::uint64_t>(static_cast<std::int64_t>(index(axis)) + kAxisOffset) &
           kAxisMask);
  }
  auto it = voxels_.find(key);
  if (it == voxels_.end()) {
    if (voxels_.size() >= config_.max_voxels) {
      ++points_dropped_;
      return;
    }
    it = voxels_.emplace(key, Voxel{}).first;
  }
  it->second.sum += p_world;
  it->second.intensity_sum += intensity;
  ++it->second.count;
  ++points_added_;
}

std::vector<MapPoint> VoxelMap::points() const {
  std::vector<std::pair<std::uint64_t, const Voxel*>> sorted;
  sorted.reserve(voxels_.size());
  for (const auto& [key, voxel] : voxels_) {
    sorted.emplace_back(key, &voxel);
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MapPoint> points;
  points.reserve(sorted.size());
  for (const auto& [key, voxel] : sorted) {
    const double n = voxel->count;
    points.push_back(
        {voxel->sum / n, static_cast<std::uint8_t>(std::lround(voxel->intensity_sum / n))});
  }
  return points;
}

}  // namespace ekfslam::viz
