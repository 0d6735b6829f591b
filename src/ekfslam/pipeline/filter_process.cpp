// EkfSlamEstimator::current_process(), apart from the filter's step (ekf_slam.cpp): what
// loop closure reads of a filter process.

#include "ekfslam/pipeline/ekf_slam.hpp"

namespace ekfslam::pipeline {

FilterProcess EkfSlamEstimator::current_process() const {
  FilterProcess process;
  process.T_world_anchor = T_world_start_;
  process.T_world_cam = world_pose();
  process.pose_covariance = process_pose_covariance();
  process.features = map_features(state_, frame_in_world());
  process.descriptors = map_descriptors_;
  return process;
}

}  // namespace ekfslam::pipeline
