#pragma once
// Internal: the public Result of an estimator's step (Slam::process()).

#include "ekfslam/api/result.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam::api {

/// The 4×4 rigid transform of a pose.
[[nodiscard]] Eigen::Isometry3d to_isometry(const core::Pose& T);
/// The pose of a rigid transform (its rotation orthonormal).
[[nodiscard]] core::Pose from_isometry(const Eigen::Isometry3d& T);

/// The reason of a reset as FilterDiagnostics::reset_reason spells it; none for "".
/// Throws std::logic_error for a name it does not know.
[[nodiscard]] ResetReason parse_reset_reason(const std::string& reason);

/// The step as a Result: the pose, its covariance mapped from [r, q] (7×7) to [δp, δθ]
/// (core::minimal_pose_covariance), the odometry's and the filter's diagnostics. Throws
/// std::logic_error when the step has no pose covariance (every method of Slam has one).
[[nodiscard]] Result result_from_step(const pipeline::StepResult& step);

}  // namespace ekfslam::api
