#include "ekfslam/baseline/rgbd_input.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/usable_pixels.hpp"

namespace ekfslam::baseline {

RgbdInputConverter::RgbdInputConverter(const camera::PinholeCamera& camera,
                                       const frontend::IntensityMapping& intensity,
                                       double min_confidence_ratio)
    : camera_(camera), intensity_(intensity), min_confidence_ratio_(min_confidence_ratio) {
  const camera::CameraIntrinsics& K = camera.intrinsics();
  camera_matrix_ = (cv::Mat_<double>(3, 3) << K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0);
  if (camera.has_distortion()) {
    const cv::Mat distortion = (cv::Mat_<double>(1, 5) << K.k1, K.k2, K.p1, K.p2, K.k3);
    cv::initUndistortRectifyMap(camera_matrix_, distortion, cv::Mat(), camera_matrix_,
                                cv::Size(K.width, K.height), CV_32FC1, undistort_map_x_,
                                undistort_map_y_);
  }
}

const cv::Mat& RgbdInputConverter::z_per_radial_range() {
  if (z_per_radial_range_.empty()) {
    z_per_radial_range_ = cv::Mat(camera_.height(), camera_.width(), CV_32FC1, cv::Scalar(0));
    for (int v = 0; v < camera_.height(); ++v) {
      auto* row = z_per_radial_range_.ptr<float>(v);
      for (int u = 0; u < camera_.width(); ++u) {
        const auto ray = camera_.back_project(Vec2(u, v), 1.0, camera::RangeType::radial);
        row[u] = ray ? static_cast<float>(ray->z()) : 0.0f;
      }
    }
  }
  return z_per_radial_range_;
}

RgbdImages RgbdInputConverter::convert(const io::Frame& frame) {
  frontend::validate_frame(frame, "OpenCV baseline");
  if (frame.intensity.cols != camera_.width() || frame.intensity.rows != camera_.height()) {
    throw InputError("OpenCV baseline: frame of " + std::to_string(frame.intensity.cols) + "x" +
                     std::to_string(frame.intensity.rows) + " pixels, but the camera has " +
                     std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  }
  const cv::Mat usable = frontend::usable_pixel_mask(
      frame, frontend::confidence_threshold(frame, min_confidence_ratio_));
  const bool has_points = !frame.points.empty();
  const bool radial = frame.range_type == camera::RangeType::radial;
  const cv::Mat* z_factor = radial && !has_points ? &z_per_radial_range() : nullptr;

  RgbdImages out;
  out.depth = cv::Mat(frame.range.size(), CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < out.depth.rows; ++v) {
    const auto* mask = usable.ptr<std::uint8_t>(v);
    const auto* range = frame.range.ptr<float>(v);
    const auto* points = has_points ? frame.points.ptr<cv::Vec3f>(v) : nullptr;
    const auto* factor = z_factor ? z_factor->ptr<float>(v) : nullptr;
    auto* depth = out.depth.ptr<float>(v);
    for (int u = 0; u < out.depth.cols; ++u) {
      if (mask[u] == 0) {
        continue;
      }
      depth[u] = points ? points[u][2] : factor ? range[u] * factor[u] : range[u];
    }
  }
  out.grey = frontend::to_detector_image(frame, intensity_);
  if (!undistort_map_x_.empty()) {
    cv::Mat grey, depth;
    cv::remap(out.grey, grey, undistort_map_x_, undistort_map_y_, cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::remap(out.depth, depth, undistort_map_x_, undistort_map_y_, cv::INTER_NEAREST,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    out.grey = grey;
    out.depth = depth;
  }
  return out;
}

}  // namespace ekfslam::baseline
