#pragma once
// Every method `ekfslam run --method` accepts: the core's estimators (vro, ekf, ekf-fr,
// pipeline/run_sequence.hpp), then the OpenCV baselines when ekfslam is built with them
// (EKFSLAM_BUILD_BASELINES).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ekfslam/pipeline/estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"

namespace ekfslam::methods {

/// vro, ekf, ekf-fr, ekf-fr-lc (when built with loop closure), then the baselines (cv-rgbd, cv-icp,
/// cv-rgbd-icp, cv-fast-icp).
[[nodiscard]] std::vector<std::string> method_names();

/// Whether a method draws random numbers (vro, ekf, ekf-fr: its runs differ by seed) or is
/// deterministic (the baselines ignore the seed). Throws ConfigError for an unknown method.
[[nodiscard]] bool method_uses_seed(const std::string& method);

/// Builds the estimator of `method`; throws ConfigError naming the known methods for an
/// unknown one, and for an invalid configuration.
[[nodiscard]] std::unique_ptr<pipeline::Estimator> make_estimator(
    const std::string& method, const pipeline::MethodConfig& config, const core::Pose& T_world_cam0,
    std::uint64_t seed);

}  // namespace ekfslam::methods
