#pragma once
// The VRO part of a StepResult, shared by every estimator that runs VRO.

#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

/// A StepResult with the frame's timestamp and the VRO diagnostics and stage times filled,
/// and, when `record_features`, the pixels of the VRO inliers in `current` (frame k).
StepResult step_from_vro(double timestamp, const frontend::VroResult& vro,
                         const frontend::FrameFeatures& current, bool record_features);

}  // namespace ekfslam::pipeline
