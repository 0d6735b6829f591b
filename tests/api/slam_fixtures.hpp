#pragma once
// Box-room frames (support/box_room.hpp) and views of them for the facade's tests.

#include <vector>

#include "ekfslam/ekfslam.hpp"
#include "support/box_room.hpp"

namespace ekfslam::test {

/// A view of a single-channel cv::Mat.
inline ImageView view_of(const cv::Mat& image) {
  const PixelFormat format = image.depth() == CV_8U    ? PixelFormat::u8
                             : image.depth() == CV_16U ? PixelFormat::u16
                                                       : PixelFormat::f32;
  return {image.data, image.cols, image.rows, format, image.step[0]};
}

inline Camera box_room_camera() {
  return {box_room_intrinsics(), camera::RangeType::z_depth};
}

/// Frames k = 0..n−1 along a path moving 2 cm per frame along x and z, 1° of yaw.
inline std::vector<io::Frame> box_room_frames(int n) {
  const camera::PinholeCamera camera(box_room_intrinsics());
  std::vector<io::Frame> frames;
  for (int k = 0; k < n; ++k) {
    core::Pose T;
    T.t = Vec3(0.02 * k, 0.0, 0.02 * k);
    T.q = core::quat_from_rotation_vector(Vec3(0.0, 0.0175 * k, 0.0));
    frames.push_back(render_box_room(camera, T));
    frames.back().timestamp = 0.1 * k;
  }
  return frames;
}

}  // namespace ekfslam::test
