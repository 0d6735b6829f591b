#include "ekfslam/sim/wall_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ekfslam::sim {

camera::CameraIntrinsics sr4000_nominal_intrinsics() {
  camera::CameraIntrinsics K;
  K.width = 176;
  K.height = 144;
  K.fx = 0.5 * K.width / std::tan(0.5 * 43.6 * std::numbers::pi / 180.0);
  K.fy = 0.5 * K.height / std::tan(0.5 * 34.6 * std::numbers::pi / 180.0);
  K.cx = 0.5 * (K.width - 1);
  K.cy = 0.5 * (K.height - 1);
  return K;
}

WallScene::WallScene(core::RandomSource& rng, double wall_z) : wall_z_(wall_z) {
  constexpr int kWaves = 24;
  for (int i = 0; i < kWaves; ++i) {
    const double wavelength = 0.04 * std::pow(1.35, i % 12);  // 4 cm .. 1 m
    const double angle = rng.uniform(0.0, std::numbers::pi);
    const double k = 2.0 * std::numbers::pi / wavelength;
    waves_.push_back(
        {k * std::cos(angle), k * std::sin(angle), rng.uniform(0.0, 2.0 * std::numbers::pi)});
  }
}

double WallScene::albedo(double x, double y) const {
  double s = 0.0;
  for (const Wave& w : waves_) {
    s += std::sin(w.kx * x + w.ky * y + w.phase);
  }
  return 0.6 + 0.4 * std::tanh(s / std::sqrt(static_cast<double>(waves_.size())));
}

io::Frame WallScene::render(const camera::PinholeCamera& camera, const core::Pose& T_world_cam,
                            double timestamp, core::RandomSource& rng) const {
  constexpr double kAmplitudeScale = 2000.0;  // amplitude of albedo 1 at 1 m, head-on
  constexpr double kAmplitudeNoise = 3.0;
  constexpr double kRangeNoiseAt1000 = 0.004;  // range σ [m] at amplitude 1000
  const int w = camera.width(), h = camera.height();
  io::Frame frame(camera);
  frame.timestamp = timestamp;
  frame.range_type = camera::RangeType::radial;
  frame.intensity = cv::Mat(h, w, CV_16UC1, cv::Scalar(0));
  frame.range = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  frame.confidence = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  const Mat3 R = T_world_cam.rotation();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto ray_cam = camera.back_project(Vec2(u, v), 1.0, camera::RangeType::radial);
      if (!ray_cam) {
        continue;
      }
      const Vec3 dir = R * *ray_cam;  // unit ray in the world
      if (dir.z() <= 1e-6) {
        continue;
      }
      const double range = (wall_z_ - T_world_cam.t.z()) / dir.z();
      if (range <= 0.0) {
        continue;
      }
      const Vec3 hit = T_world_cam.t + range * dir;
      const double amplitude =
          kAmplitudeScale * albedo(hit.x(), hit.y()) * dir.z() / (range * range);
      const double sigma = kRangeNoiseAt1000 * 1000.0 / std::max(amplitude, 50.0);
      frame.intensity.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(
          std::clamp(amplitude + rng.normal(0.0, kAmplitudeNoise), 0.0, 65535.0));
      frame.range.at<float>(v, u) = static_cast<float>(range + rng.normal(0.0, sigma));
      frame.confidence.at<float>(v, u) = static_cast<float>(std::min(amplitude / 400.0, 7.0));
    }
  }
  return frame;
}

io::Trajectory wall_trajectory(int frames, double fps) {
  io::Trajectory trajectory;
  for (int k = 0; k < frames; ++k) {
    const double t = k / fps;
    core::Pose T;
    T.t = Vec3(0.2 * t, 0.02 * std::sin(t), 0.1 * t);
    T.q = core::quat_from_rotation_vector(Vec3(0.02 * std::sin(0.5 * t), 0.05 * t, 0.0));
    trajectory.push_back({t, T});
  }
  return trajectory;
}

}  // namespace ekfslam::sim
