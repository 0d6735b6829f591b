// EkfSlamEstimator::current_process(), apart from the filter's step (ekf_slam.cpp): what
// loop closure reads of a filter process.

#include "ekfslam/pipeline/ekf_slam.hpp"

namespace ekfslam::pipeline {

FilterProcess EkfSlamEstimator::current_process() const {
  FilterProcess process;
  process.T_world_anchor = T_world_anchor_;
  process.T_world_cam = state_.T_world_cam();
  process.pose_covariance = state_.P.topLeftCorner<7, 7>();
  process.features = map_features(state_);
  process.descriptors = map_descriptors_;
  return process;
}

}  // namespace ekfslam::pipeline
