#pragma once
// The baselines as methods.hpp sees them: baseline_methods.cpp when ekfslam is built with
// them, without_baselines.cpp (none) otherwise.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ekfslam/pipeline/estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"

namespace ekfslam::methods {

/// The baselines' method names; empty without them.
[[nodiscard]] std::vector<std::string> baseline_method_names();

/// The estimator of baseline `method`; nullptr when `method` is not a baseline.
[[nodiscard]] std::unique_ptr<pipeline::Estimator> make_baseline_estimator(
    const std::string& method, const pipeline::MethodConfig& config,
    const core::Pose& T_world_cam0);

}  // namespace ekfslam::methods
