#include "ekfslam/frontend/range_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "ekfslam/core/error.hpp"

namespace ekfslam::frontend {

namespace {

bool valid_range(float d) {
  return std::isfinite(d) && d > 0.0f;
}

/// |K⁻¹ (u, v, 1)| per pixel: the radial distance per unit of z depth.
std::vector<double> ray_lengths(const camera::PinholeCamera& camera, int width, int height) {
  const camera::CameraIntrinsics& K = camera.intrinsics();
  std::vector<double> lengths(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v) {
    const double y = (v - K.cy) / K.fy;
    for (int u = 0; u < width; ++u) {
      const double x = (u - K.cx) / K.fx;
      lengths[static_cast<std::size_t>(v * width + u)] = std::sqrt(1.0 + x * x + y * y);
    }
  }
  return lengths;
}

}  // namespace

cv::Mat range_compensated_amplitude(const cv::Mat& amplitude, const cv::Mat& range,
                                    camera::RangeType range_type,
                                    const camera::PinholeCamera& camera) {
  if (amplitude.type() != CV_16UC1 || range.type() != CV_32FC1 ||
      amplitude.size() != range.size()) {
    throw InputError(
        "range_compensated_amplitude: needs a CV_16UC1 amplitude and a CV_32FC1 "
        "range of the same size, not " +
        cv::typeToString(amplitude.type()) + " and " + cv::typeToString(range.type()));
  }
  const int w = amplitude.cols, h = amplitude.rows;
  std::vector<double> lengths;
  if (range_type == camera::RangeType::z_depth) {
    lengths = ray_lengths(camera, w, h);
  }
  // d² per pixel, NaN where the range is not valid.
  cv::Mat d2(amplitude.size(), CV_64FC1);
  std::vector<double> valid;
  valid.reserve(amplitude.total());
  for (int v = 0; v < h; ++v) {
    const auto* r = range.ptr<float>(v);
    auto* out = d2.ptr<double>(v);
    for (int u = 0; u < w; ++u) {
      if (!valid_range(r[u])) {
        out[u] = std::nan("");
        continue;
      }
      const double d = lengths.empty() ? static_cast<double>(r[u])
                                       : r[u] * lengths[static_cast<std::size_t>(v * w + u)];
      out[u] = d * d;
      valid.push_back(d * d);
    }
  }
  if (valid.empty()) {
    return amplitude.clone();
  }
  const auto middle = valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2);
  std::nth_element(valid.begin(), middle, valid.end());
  const double fill = *middle;

  cv::Mat compensated(amplitude.size(), CV_64FC1);
  double largest = 0.0;
  for (int v = 0; v < h; ++v) {
    const auto* a = amplitude.ptr<std::uint16_t>(v);
    const auto* s = d2.ptr<double>(v);
    auto* out = compensated.ptr<double>(v);
    for (int u = 0; u < w; ++u) {
      out[u] = a[u] * (std::isnan(s[u]) ? fill : s[u]);
      largest = std::max(largest, out[u]);
    }
  }
  cv::Mat result(amplitude.size(), CV_16UC1, cv::Scalar(0));
  if (largest <= 0.0) {
    return result;
  }
  const double scale = 65535.0 / largest;
  for (int v = 0; v < h; ++v) {
    const auto* c = compensated.ptr<double>(v);
    auto* out = result.ptr<std::uint16_t>(v);
    for (int u = 0; u < w; ++u) {
      out[u] = static_cast<std::uint16_t>(std::lround(c[u] * scale));
    }
  }
  return result;
}

}  // namespace ekfslam::frontend
