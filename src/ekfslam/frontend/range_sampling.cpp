#include "ekfslam/frontend/range_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ekfslam/frontend/usable_pixels.hpp"

namespace ekfslam::frontend {
namespace {

bool valid_range(float r) {
  return std::isfinite(r) && r > 0.0f;
}

}  // namespace

RangeSample sample_range(const cv::Mat& range, const cv::Mat& points, const Vec2& pixel, int u,
                         int v, double sigma_range_m, const RangeSamplingConfig& config) {
  const bool has_points = !points.empty();
  RangeSample nearest;
  nearest.range = range.at<float>(v, u);
  if (has_points) {
    const cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
    nearest.sensor_point = Vec3(p[0], p[1], p[2]);
  }
  if (config.mode == RangeSampling::nearest) {
    return nearest;
  }
  const int u0 = static_cast<int>(std::floor(pixel.x()));
  const int v0 = static_cast<int>(std::floor(pixel.y()));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= range.cols || v0 + 1 >= range.rows) {
    return nearest;
  }
  const double a = pixel.x() - u0;  // weights of the right column and of the lower row
  const double b = pixel.y() - v0;
  const double weights[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
  const int du[4] = {0, 1, 0, 1};
  const int dv[4] = {0, 0, 1, 1};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  RangeSample out;
  out.interpolated = true;
  Vec3 point = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    const float r = range.at<float>(v0 + dv[i], u0 + du[i]);
    if (!valid_range(r)) {
      return nearest;
    }
    lo = std::min(lo, static_cast<double>(r));
    hi = std::max(hi, static_cast<double>(r));
    out.range += weights[i] * r;
    if (has_points) {
      const cv::Vec3f& p = points.at<cv::Vec3f>(v0 + dv[i], u0 + du[i]);
      if (!valid_sensor_point(p)) {
        return nearest;
      }
      point += weights[i] * Vec3(p[0], p[1], p[2]);
    }
  }
  if (!(hi - lo <= config.max_spread_sigmas * sigma_range_m)) {
    return nearest;  // a depth edge between the four: no surface to interpolate on
  }
  if (has_points) {
    out.sensor_point = point;
  }
  return out;
}

}  // namespace ekfslam::frontend
