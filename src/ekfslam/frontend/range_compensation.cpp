#include "ekfslam/frontend/range_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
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

void check_inputs(const cv::Mat& amplitude, const cv::Mat& range, const char* who) {
  if (amplitude.type() != CV_16UC1 || range.type() != CV_32FC1 ||
      amplitude.size() != range.size()) {
    throw InputError(std::string(who) +
                     ": needs a CV_16UC1 amplitude and a CV_32FC1 range of the same size, not " +
                     cv::typeToString(amplitude.type()) + " and " + cv::typeToString(range.type()));
  }
}

/// The radial distance of pixel (u, v), or NaN where its range is not valid.
class RadialDistance {
 public:
  RadialDistance(const cv::Mat& range, camera::RangeType range_type,
                 const camera::PinholeCamera& camera)
      : range_(range) {
    if (range_type == camera::RangeType::z_depth) {
      lengths_ = ray_lengths(camera, range.cols, range.rows);
    }
  }
  double operator()(int u, int v) const {
    const float r = range_.at<float>(v, u);
    if (!valid_range(r)) {
      return std::nan("");
    }
    return lengths_.empty() ? static_cast<double>(r)
                            : r * lengths_[static_cast<std::size_t>(v * range_.cols + u)];
  }

 private:
  const cv::Mat& range_;
  std::vector<double> lengths_;
};

}  // namespace

double amplitude_falloff_exponent(const cv::Mat& amplitude, const cv::Mat& range,
                                  camera::RangeType range_type,
                                  const camera::PinholeCamera& camera) {
  check_inputs(amplitude, range, "amplitude_falloff_exponent");
  constexpr std::size_t kMinPixels = 100;
  constexpr int kStride = 2;  // every other row and column: the fit needs thousands, not all
  constexpr double kMinLogDistanceSpread = 0.1;
  const RadialDistance distance(range, range_type, camera);
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (int v = 0; v < amplitude.rows; v += kStride) {
    const auto* a = amplitude.ptr<std::uint16_t>(v);
    for (int u = 0; u < amplitude.cols; u += kStride) {
      const double d = distance(u, v);
      if (std::isnan(d) || a[u] == 0) {
        continue;
      }
      const double x = std::log(d), y = std::log(static_cast<double>(a[u]));
      n += 1.0;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
  }
  if (n < static_cast<double>(kMinPixels)) {
    return std::nan("");
  }
  const double var_x = sxx / n - (sx / n) * (sx / n);
  if (!(var_x >= kMinLogDistanceSpread * kMinLogDistanceSpread)) {
    return std::nan("");
  }
  return (sxy / n - (sx / n) * (sy / n)) / var_x;
}

cv::Mat range_compensated_amplitude(const cv::Mat& amplitude, const cv::Mat& range,
                                    camera::RangeType range_type,
                                    const camera::PinholeCamera& camera) {
  check_inputs(amplitude, range, "range_compensated_amplitude");
  const int w = amplitude.cols, h = amplitude.rows;
  const RadialDistance distance(range, range_type, camera);
  // d² per pixel, NaN where the range is not valid.
  cv::Mat d2(amplitude.size(), CV_64FC1);
  std::vector<double> valid;
  valid.reserve(amplitude.total());
  for (int v = 0; v < h; ++v) {
    auto* out = d2.ptr<double>(v);
    for (int u = 0; u < w; ++u) {
      const double d = distance(u, v);
      out[u] = d * d;  // NaN stays NaN
      if (!std::isnan(d)) {
        valid.push_back(d * d);
      }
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

FalloffVote::FalloffVote(std::size_t window) : window_(window) {
  if (window_ == 0) {
    throw std::invalid_argument("FalloffVote: the window must hold at least one frame");
  }
}

bool FalloffVote::compensate(double exponent) {
  if (!std::isnan(exponent)) {
    recent_.push_back(exponent);
    if (recent_.size() > window_) {
      recent_.pop_front();
    }
  }
  if (recent_.empty()) {
    return false;
  }
  std::vector<double> sorted(recent_.begin(), recent_.end());
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle < kRawFalloffBelow;
}

}  // namespace ekfslam::frontend
