#pragma once
// Synthetic frames for the feature tests: a seeded blob texture seen over a constant range
// plane by a distortion-free pinhole camera.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::test {

constexpr int kSceneWidth = 320;
constexpr int kSceneHeight = 240;
constexpr double kSceneRange = 2.0;  // metres

inline camera::CameraIntrinsics scene_intrinsics() {
  camera::CameraIntrinsics k;
  k.width = kSceneWidth;
  k.height = kSceneHeight;
  k.fx = 300.0;
  k.fy = 310.0;
  k.cx = 159.5;
  k.cy = 119.5;
  return k;
}

/// Grey blobs and boxes of random size and value on a mid-grey background, lightly blurred
/// (seeded: the same seed gives the same image).
inline cv::Mat blob_texture(std::uint64_t seed, int width = kSceneWidth,
                            int height = kSceneHeight) {
  cv::RNG rng(seed);
  cv::Mat image(height, width, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < 260; ++k) {
    const cv::Point centre(rng.uniform(0, width), rng.uniform(0, height));
    const int radius = rng.uniform(2, 12);
    cv::circle(image, centre, radius, cv::Scalar(rng.uniform(0, 256)), cv::FILLED, cv::LINE_AA);
  }
  for (int k = 0; k < 60; ++k) {
    const cv::Point corner(rng.uniform(0, width), rng.uniform(0, height));
    const cv::Size size(rng.uniform(4, 20), rng.uniform(4, 20));
    cv::rectangle(image, cv::Rect(corner, size), cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

/// A frame of `intensity` over the plane at kSceneRange (z depth unless told otherwise).
inline io::Frame plane_frame(const cv::Mat& intensity,
                             camera::RangeType range_type = camera::RangeType::z_depth) {
  io::Frame frame{camera::PinholeCamera(scene_intrinsics())};
  frame.intensity = intensity;
  frame.range = cv::Mat(intensity.size(), CV_32FC1, cv::Scalar(kSceneRange));
  frame.range_type = range_type;
  return frame;
}

}  // namespace ekfslam::test
