#pragma once
// What Slam::process() returns for one frame. Frames and units: docs/library.md.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "ekfslam/core/types.hpp"
#include "ekfslam/pipeline/estimator.hpp"

namespace ekfslam {

/// Why the filter restarted at a step (ekf-fr; SPEC §5, §8).
enum class ResetReason {
  none,         ///< no reset
  consistency,  ///< the consistency test failed
  vro_failure,  ///< the odometry failed: a new filter process at the next good frame
  odometry,     ///< the pose left the VRO chain's covariance (ekf.odometry_check)
  covariance,   ///< the covariance stopped being positive definite
  non_finite,   ///< a NaN or infinity in the state
};

/// "none", "consistency", "vro_failure", "odometry", "covariance", "non_finite".
[[nodiscard]] const char* to_string(ResetReason reason);

/// The filter's consistency test of a step (SPEC §5); the defaults for vro.
struct ConsistencyStatus {
  bool tested = false;              ///< there were stable features to test
  std::size_t stable_features = 0;  ///< features tracked long enough to be tested
  double pass_ratio = 1.0;          ///< share of them whose time-averaged NIS passed
  bool reset = false;               ///< the filter restarted at this step
  ResetReason reset_reason = ResetReason::none;
};

/// Milliseconds per named stage of a step, in the order the stages ran.
using StageTimes = pipeline::StageTimes;

/// A map feature: id, world point [m] and its 3×3 covariance [m²].
using MapFeature = pipeline::MapFeature;

struct Result {
  double timestamp = 0.0;  ///< [s], as given
  /// The camera's pose in the world (camera-to-world: p_world = T_world_cam · p_cam).
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  /// Covariance of the pose error e = [δp; δθ] (6×6): δp = p − p̂ [m] in the world frame,
  /// δθ [rad] the rotation vector of the error in the camera frame, R = R̂ · Exp(δθ).
  Mat6 covariance = Mat6::Zero();
  /// The odometry failed on a new frame (too few matches, a blank frame, ...): zero motion
  /// with a large covariance.
  bool odometry_failed = false;
  /// The frame repeated the previous one exactly (a frozen sensor): the estimate holds.
  bool repeated_frame = false;
  std::string odometry_status;  ///< the odometry's status, e.g. "ok" (docs/formats.md)
  std::size_t keypoints = 0;
  std::size_t matches = 0;
  std::size_t inliers = 0;   ///< the odometry's RANSAC inliers
  std::size_t map_size = 0;  ///< features in the map after the step (0 for vro)
  ConsistencyStatus consistency;
  StageTimes ms_per_stage;  ///< the estimator's stages
  double process_ms = 0.0;  ///< wall time of the whole process() call
};

}  // namespace ekfslam
