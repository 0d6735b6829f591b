#pragma once
// A snapshot of the EKF's map (Estimator::map()).

#include <vector>

#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

/// Every feature of `state` with its world point and 3×3 covariance block, in state order;
/// `T_world_frame` is the state's frame in the world (the identity for a world-frame state),
/// the points and covariances are carried by it.
[[nodiscard]] std::vector<MapFeature> map_features(const filter::EkfState& state,
                                                   const core::Pose& T_world_frame = {});

}  // namespace ekfslam::pipeline
