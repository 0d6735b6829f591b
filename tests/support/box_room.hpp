#pragma once
// A z-depth (Kinect-style) camera inside a textured box room, rendered by ray casting: five
// planes (walls at x = ±1.5 m, floor and ceiling at y = ±1 m, back wall at z = 3 m), so that
// depth-only ICP is constrained along every axis, unlike a single wall.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::test {

inline camera::CameraIntrinsics box_room_intrinsics() {
  camera::CameraIntrinsics K;
  K.width = 320;
  K.height = 240;
  K.fx = K.fy = 280.0;
  K.cx = 159.5;
  K.cy = 119.5;
  return K;
}

/// Albedo in [0, 1] of a point on a plane with in-plane coordinates (a, b) [m].
inline double box_room_albedo(double a, double b) {
  // Wavelengths 0.25 .. 2 m: ≥ 28 px at the back wall, still ≥ 3 px at the coarsest level
  // of OpenCV's 4-level pyramids (no aliasing), with gradients everywhere.
  constexpr double kWaves[][3] = {{3.0, 1.0, 0.0},    {-1.0, 4.0, 1.0},  {6.0, -5.0, 2.0},
                                  {8.0, 7.0, 0.5},    {-11.0, 6.0, 1.5}, {4.0, 13.0, 2.5},
                                  {-17.0, -9.0, 0.7}, {21.0, -12.0, 1.2}};
  double s = 0.0;
  for (const auto& w : kWaves) {
    s += std::sin(w[0] * a + w[1] * b + w[2]);
  }
  return 0.5 + 0.5 * std::tanh(2.0 * s);
}

/// The frame seen from T_world_cam: 8-bit intensity and z depth.
inline io::Frame render_box_room(const camera::PinholeCamera& camera,
                                 const core::Pose& T_world_cam) {
  io::Frame frame(camera);
  frame.range_type = camera::RangeType::z_depth;
  frame.intensity = cv::Mat(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  frame.range = cv::Mat(camera.height(), camera.width(), CV_32FC1, cv::Scalar(0));
  const Mat3 R = T_world_cam.rotation();
  const Vec3& o = T_world_cam.t;
  struct Plane {
    int axis;
    double value;
  };
  constexpr Plane kPlanes[] = {{0, -1.5}, {0, 1.5}, {1, -1.0}, {1, 1.0}, {2, 3.0}};
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const auto ray_cam = camera.back_project(Vec2(u, v), 1.0, camera::RangeType::z_depth);
      if (!ray_cam) {
        continue;
      }
      const Vec3 dir = R * *ray_cam;  // z = 1 in the camera: the hit distance is the z depth
      double z = std::numeric_limits<double>::infinity();
      int hit_axis = -1;
      for (const Plane& plane : kPlanes) {
        if (std::abs(dir[plane.axis]) < 1e-9) {
          continue;
        }
        const double t = (plane.value - o[plane.axis]) / dir[plane.axis];
        if (t > 0.0 && t < z) {
          z = t;
          hit_axis = plane.axis;
        }
      }
      if (hit_axis < 0) {
        continue;
      }
      const Vec3 p = o + z * dir;
      const double a = p[(hit_axis + 1) % 3], b = p[(hit_axis + 2) % 3];
      frame.intensity.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(std::clamp(20.0 + 215.0 * box_room_albedo(a, b), 0.0, 255.0));
      frame.range.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return frame;
}

}  // namespace ekfslam::test
