#pragma once
// The estimators (vro, ekf, ekf-fr, baselines) behind one interface: one call per frame,
// returning the pose estimate and the step's diagnostics.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::pipeline {

/// Milliseconds spent per named stage of one step, in the order the stages ran.
using StageTimes = std::vector<std::pair<std::string, double>>;

/// What became of a map feature at a step (the colours of the paper's Fig. 3).
enum class FeatureStatus {
  not_predicted,           ///< not predicted visible (out of view, or added after the search)
  unmatched,               ///< predicted visible, no individually compatible match
  outlier,                 ///< an ICM that was neither an LII nor an HII
  low_innovation_inlier,   ///< SPEC §4.C
  high_innovation_inlier,  ///< SPEC §4.E
};

/// One map feature at the end of a step, for the visualization.
struct FeatureRecord {
  std::uint64_t id = 0;
  Vec3 p_world_feature = Vec3::Zero();  ///< x̂_k|k
  FeatureStatus status = FeatureStatus::not_predicted;
  /// ĥ_k|k−1 and S_k|k−1 (2×2, pixels²) of the search (SPEC §4.B); zero when not predicted.
  Vec2 predicted_pixel = Vec2::Zero();
  Mat2 S = Mat2::Zero();
};

/// What became of the step's map update (SPEC §4.C–E).
enum class UpdateOutcome {
  none,               ///< no search this step (the first frame, a repeated frame)
  updated,            ///< partial update 1 with the LIIs, then the HII rescue
  too_few_icms,       ///< fewer ICMs than EkfSlamConfig::min_icms_for_update: prediction only
  no_consensus,       ///< fewer LIIs than EkfSlamConfig::min_liis_for_update: prediction only
  update_failed,      ///< partial update 1 failed numerically: prediction only
  prediction_failed,  ///< the odometry's pose change or covariance was not finite: no step
};

/// "none", "updated", "too_few_icms", "no_consensus", "update_failed", "prediction_failed".
const char* to_string(UpdateOutcome outcome);

/// What an EKF step did (SPEC §4–§6), for the run log and the visualization.
struct FilterDiagnostics {
  std::size_t map_size = 0;           ///< features after the step
  std::size_t predicted_visible = 0;  ///< SPEC §4.B
  std::size_t icms = 0;               ///< individually compatible matches
  std::size_t liis = 0;               ///< low-innovation inliers (§4.C)
  std::size_t hiis = 0;               ///< high-innovation inliers (§4.E)
  std::size_t hypotheses = 0;         ///< in-filter RANSAC hypotheses
  /// With ekf.update_iterations > 1: the linearizations partial updates 1 and 2 used
  /// together (filter::UpdateResult::iterations); 0 otherwise.
  std::size_t update_iterations = 0;
  UpdateOutcome update = UpdateOutcome::none;
  /// d² of the pose against the VRO chain of the process (odometry_check.hpp), after the
  /// step's updates; 0 when not checked.
  double odometry_d2 = 0.0;
  /// σ [px] of R at this step: the configured one, or the online estimate
  /// (frontend/keypoint_noise.hpp).
  double pixel_sigma_px = 0.0;
  /// σ_d [px] of the map's drift at this step (ekf.landmark_drift_px, or the online estimate
  /// of frontend/keypoint_drift.hpp).
  double landmark_drift_px = 0.0;
  /// The factor on the point noise's σ along a new landmark's ray at this step: 1, or the
  /// online estimate (frontend/range_noise.hpp, ekf.estimate_range_sigma).
  double range_sigma_scale = 1.0;
  /// The factor on VRO's covariance in the prediction (EkfSlamConfig::shared_odometry; 1
  /// when ignored).
  double odometry_inflation = 1.0;
  std::size_t range_updates = 0;   ///< inliers whose range updated the filter (observe_range)
  std::size_t range_rejected = 0;  ///< inliers whose range failed its gate (observe_range)
  double range_nis_sum = 0.0;      ///< Σ ν²/S of the ranges used (observe_range)
  std::size_t features_added = 0;
  std::size_t features_removed = 0;
  // SPEC §5
  bool tested = false;  ///< there were stable features
  std::size_t stable_features = 0;
  double pass_ratio = 1.0;
  /// How likely so many failing stable features are for a consistent filter
  /// (filter::ConsistencyResult::failure_p_value; 1 when not tested).
  double failure_p_value = 1.0;
  bool reset = false;
  /// "consistency", "vro_failure", "odometry", "covariance", "non_finite"
  std::string reset_reason;
  std::vector<double> stable_nis;  ///< time-averaged NIS of each stable feature
  bool covariance_repaired = false;
  // Milliseconds per filter stage (summed over a reset's rerun).
  double predict_match_ms = 0.0;  ///< §4.B: prediction and ICM search
  double ransac_ms = 0.0;         ///< §4.C
  double update_ms = 0.0;         ///< §4.D–E
  double map_ms = 0.0;            ///< §6 and new processes
  double consistency_ms = 0.0;    ///< §5
  /// One per map feature after the step, in state order; filled only when the estimator
  /// records features (Estimator::set_record_features).
  std::vector<FeatureRecord> features;
};

struct StepResult {
  double timestamp = 0.0;
  core::Pose T_world_cam;
  /// Covariance of [r, q] (7×7) in the world frame where the method has one: vro's
  /// dead-reckoning covariance, the EKF's pose covariance plus, after a reset, the drift before
  /// it (world_pose_covariance.hpp).
  std::optional<Mat7> pose_covariance;
  // Visual-range odometry of this step.
  bool vro_failed = false;
  std::string vro_status;
  bool vro_retried = false;  ///< VRO matched again with the relaxed ratio (VroConfig::retry_ratio)
  /// VRO's guided retry (VroConfig::guided_retry) ran; vro_guided_prior names the prior
  /// of the result ("constant_velocity" or "identity"; "none" when it did not run).
  bool vro_guided = false;
  std::string vro_guided_prior = "none";
  std::size_t keypoints = 0;
  int detection_passes = 0;  ///< feature detector runs (FeatureConfig::min_keypoints)
  /// The detector saw the amplitude range-compensated; the falloff exponent measured for
  /// features.intensity_range_compensation: auto (NaN when not measured).
  bool range_compensated = false;
  double amplitude_falloff = std::numeric_limits<double>::quiet_NaN();
  std::size_t matches = 0;
  std::size_t inliers = 0;
  StageTimes ms_per_stage;
  /// Set by run_sequence(): frames missing just before this one, judged from the gap to the
  /// previous frame's timestamp (dropped frames); 0 for a regular gap.
  std::size_t frames_dropped = 0;
  /// Pixels in frame k of the VRO inliers; filled only when the estimator records features.
  std::vector<Vec2> vro_inlier_pixels;
  /// EKF methods only.
  std::optional<FilterDiagnostics> filter;
  /// Loop-closing methods only (ekf-fr-lc): for each loop accepted at this step, the index
  /// (0-based, over the processed steps of the run) of the earlier step it closes on.
  std::vector<std::size_t> loops_accepted;

  double total_ms() const;
  /// The frame repeated the reference exactly (VroStatus::frozen_frame): no new measurement,
  /// flagged vro_failed but not a failure of the odometry.
  bool repeated_frame() const;
  /// The odometry failed on a new frame: vro_failed and not a repeated frame.
  bool odometry_failed() const { return vro_failed && !repeated_frame(); }
};

/// A map feature with its uncertainty, for a snapshot of the map (Estimator::map()).
struct MapFeature {
  std::uint64_t id = 0;
  Vec3 p_world_feature = Vec3::Zero();  ///< x̂_k|k [m]
  /// Its 3×3 block of the filter covariance [m²]: within the current filter process (the
  /// map starts anew at a reset; the drift before it is not included).
  Mat3 covariance = Mat3::Zero();
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// The method's name as `ekfslam run --method` spells it.
  virtual std::string name() const = 0;
  /// Processes the next frame of the sequence.
  virtual StepResult process(const io::Frame& frame) = 0;
  /// The map after the last step, in state order: the EKF methods' features; empty for the
  /// methods without a map.
  [[nodiscard]] virtual std::vector<MapFeature> map() const { return {}; }

  /// Whether process() fills the per-feature data of its result (StepResult::
  /// vro_inlier_pixels, FilterDiagnostics::features) for the visualization. Off by default:
  /// a normal run does not pay for it.
  void set_record_features(bool on) { record_features_ = on; }
  bool records_features() const { return record_features_; }

 private:
  bool record_features_ = false;
};

}  // namespace ekfslam::pipeline
