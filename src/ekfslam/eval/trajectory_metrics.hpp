#pragma once
// All trajectory metrics of one run at once (SPEC §9), for `ekfslam eval` and benchmarks:
// ATE, RPE and EPEN against ground truth, and the loop-closure EPEN of the estimate alone.
// docs/metrics.md defines each exactly.

#include <cstddef>
#include <nlohmann/json_fwd.hpp>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/eval/rpe.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct EvalOptions {
  double max_dt_s = 0.02;  ///< association: |t_gt − t_est| < max_dt_s (evaluate_ate.py)
  RpeOptions rpe;
};

/// Metrics of an estimate against ground truth. NaN marks a value that is not defined
/// (RPE with no segment, EPEN over a zero path length); JSON writes it as null.
struct TrajectoryMetrics {
  std::size_t gt_poses = 0;
  std::size_t est_poses = 0;
  std::size_t pairs = 0;  ///< associated pose pairs
  double max_dt_s = 0.0;

  // ATE after the rigid (no scale) alignment T_gt_est [m].
  double ate_rmse_m = 0.0;
  double ate_mean_m = 0.0;
  double ate_median_m = 0.0;
  double ate_max_m = 0.0;
  core::Pose ate_T_gt_est;
  bool ate_alignment_degenerate = false;

  // RPE over rpe_delta_s, per second.
  std::size_t rpe_pairs = 0;
  double rpe_delta_s = 0.0;
  double rpe_trans_rmse_m_per_s = 0.0;
  double rpe_trans_mean_m_per_s = 0.0;
  double rpe_rot_rmse_deg_per_s = 0.0;
  double rpe_rot_mean_deg_per_s = 0.0;
  double rpe_rot_gain = 0.0;    ///< RpeResult::rot_gain (1 = the true amount of rotation)
  double rpe_trans_gain = 0.0;  ///< RpeResult::trans_gain

  // Endpoint error after starting at the ground-truth pose; length from the ground truth.
  double endpoint_error_m = 0.0;
  double path_length_m = 0.0;  ///< of the ground truth over the associated time span
  double epen_pct = 0.0;

  // The paper's loop-closure EPEN of the estimate alone (meaningful for closed loops).
  double loop_closure_error_m = 0.0;
  double est_path_length_m = 0.0;
  double loop_epen_pct = 0.0;
};

/// Metrics of an estimate alone, for a loop without ground truth (the paper's EPEN).
struct LoopMetrics {
  std::size_t est_poses = 0;
  double loop_closure_error_m = 0.0;
  double est_path_length_m = 0.0;
  double loop_epen_pct = 0.0;
};

/// Associates, then computes every metric. Throws InputError for a pose with non-finite
/// values or fewer than 3 associated pairs (naming both time ranges), ConfigError for
/// options out of range.
TrajectoryMetrics evaluate_trajectory(const io::Trajectory& gt, const io::Trajectory& est,
                                      const EvalOptions& options = {});

/// The loop-closure error of `est` alone. Throws InputError for a pose with non-finite
/// values or fewer than 2 poses.
LoopMetrics evaluate_loop(const io::Trajectory& est);

/// One flat JSON object whose keys are the field names (the alignment as
/// "ate_alignment": {"t": [x, y, z], "q_wxyz": [w, x, y, z]}) plus "epen_length_source".
nlohmann::json to_json(const TrajectoryMetrics& metrics);
nlohmann::json to_json(const LoopMetrics& metrics);

}  // namespace ekfslam::eval
