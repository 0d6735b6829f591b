#include "ekfslam/pipeline/shared_odometry.hpp"

#include <algorithm>

namespace ekfslam::pipeline {

double shared_odometry_inflation(const std::vector<frontend::Match>& inliers,
                                 const std::vector<bool>& reference_in_map) {
  if (inliers.empty()) {
    return 1.0;
  }
  const auto shared = static_cast<std::size_t>(
      std::count_if(inliers.begin(), inliers.end(), [&](const frontend::Match& m) {
        return m.previous < reference_in_map.size() && reference_in_map[m.previous];
      }));
  const std::size_t n = inliers.size();
  const std::size_t independent = std::max(n - shared, kMinIndependentInliers);
  return std::max(1.0, static_cast<double>(n) / static_cast<double>(independent));
}

}  // namespace ekfslam::pipeline
