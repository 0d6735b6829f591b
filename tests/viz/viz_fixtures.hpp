#pragma once
// Small hand-made frames for the viz tests.

#include <opencv2/core.hpp>

#include "ekfslam/io/frame.hpp"

namespace ekfslam::viz::test {

/// A pinhole camera without distortion, its principal point at the image centre.
inline camera::CameraIntrinsics small_intrinsics(int width, int height, double focal) {
  camera::CameraIntrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = focal;
  K.cx = (width - 1) / 2.0;
  K.cy = (height - 1) / 2.0;
  return K;
}

/// A frame of uniform 8-bit `grey` and uniform z depth `depth_m`.
inline io::Frame flat_frame(int width, int height, double focal, int grey, float depth_m) {
  io::Frame frame{camera::PinholeCamera(small_intrinsics(width, height, focal))};
  frame.intensity = cv::Mat(height, width, CV_8UC1, cv::Scalar(grey));
  frame.range = cv::Mat(height, width, CV_32FC1, cv::Scalar(depth_m));
  frame.range_type = camera::RangeType::z_depth;
  return frame;
}

}  // namespace ekfslam::viz::test
