#pragma once
// The VRO part of a StepResult, shared by every estimator that runs VRO.

#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::pipeline {

/// A StepResult with the frame's timestamp and the VRO diagnostics and stage times filled.
StepResult step_from_vro(const io::Frame& frame, const frontend::VroResult& vro);

}  // namespace ekfslam::pipeline
