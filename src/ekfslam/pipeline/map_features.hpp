#pragma once
// A snapshot of the EKF's map (Estimator::map()).

#include <vector>

#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

/// Every feature of `state` with its world point and 3×3 covariance block, in state order.
[[nodiscard]] std::vector<MapFeature> map_features(const filter::EkfState& state);

}  // namespace ekfslam::pipeline
