#include "ekfslam/frontend/depth_edge.hpp"

#include <algorithm>
#include <cmath>

namespace ekfslam::frontend {

bool on_depth_edge(const cv::Mat& range, int u, int v, int radius, double max_step_m) {
  const double centre = range.at<float>(v, u);
  const int r0 = std::max(0, v - radius);
  const int r1 = std::min(range.rows - 1, v + radius);
  const int c0 = std::max(0, u - radius);
  const int c1 = std::min(range.cols - 1, u + radius);
  for (int r = r0; r <= r1; ++r) {
    const auto* row = range.ptr<float>(r);
    for (int c = c0; c <= c1; ++c) {
      const float value = row[c];
      if (!(std::isfinite(value) && value > 0.0f) ||
          std::abs(static_cast<double>(value) - centre) > max_step_m) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace ekfslam::frontend
