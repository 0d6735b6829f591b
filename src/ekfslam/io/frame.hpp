#pragma once
// One frame of a 3-D camera, as every dataset reader delivers it.

#include <opencv2/core/mat.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::io {

struct Frame {
  explicit Frame(camera::PinholeCamera camera_model) : camera(std::move(camera_model)) {}

  double timestamp = 0.0;  ///< seconds
  /// CV_8UC1 (grey value of a colour camera) or CV_16UC1 (ToF amplitude, 16-bit scale).
  cv::Mat intensity;
  /// CV_32FC1, metres, same size as intensity; invalid pixels are 0 or NaN.
  /// What the value means (radial distance or z depth) is `range_type`.
  cv::Mat range;
  camera::RangeType range_type = camera::RangeType::z_depth;
  /// Optional CV_32FC1 (empty when the sensor has none): the sensor's confidence per pixel,
  /// larger is better, 0 where the range is invalid. Its scale is the sensor's own.
  cv::Mat confidence;
  /// Optional CV_32FC3 (empty when the sensor has none): the sensor's own camera-frame 3-D
  /// point per pixel in metres (x right, y down, z forward), as ToF cameras such as the
  /// SR4000 deliver them; (0, 0, 0) or NaN where invalid. Back-projection uses it directly.
  cv::Mat points;
  /// The camera model of the intensity image (range and points share its pixel grid).
  camera::PinholeCamera camera;
};

}  // namespace ekfslam::io
