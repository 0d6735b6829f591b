#pragma once
// The runs of a report, read and evaluated once: each with its label and colour in every
// plot, its metrics against ground truth, its position error and pose NEES over time.

#include <optional>
#include <string>
#include <vector>

#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/report/run_record.hpp"
#include "ekfslam/report/svg_plot.hpp"

namespace ekfslam::report {

struct ReportRun {
  RunRecord record;
  std::string label;   ///< the method, or "method · folder" when methods repeat
  std::string colour;  ///< CSS colour of its lines
  std::optional<eval::TrajectoryMetrics> metrics;  ///< with ground truth
  std::optional<eval::LoopMetrics> loop;           ///< the estimate alone (≥ 2 poses)
  /// (time since ReportRuns::time_origin [s], |p_gt − T_gt_est p_est| [m]) per associated
  /// pose, after the rigid alignment of the ATE (eval::compute_ate).
  std::vector<PlotPoint> position_error;
  /// (time [s], pose NEES) per associated pose with a covariance (eval::pose_nees_samples).
  std::vector<PlotPoint> pose_nees;
  std::vector<std::string> notes;  ///< what could not be evaluated, and why
};

struct ReportRuns {
  std::vector<ReportRun> runs;
  double time_origin = 0.0;  ///< the earliest frame timestamp of all runs [s]
};

/// Labels, colours and evaluates `records` (in their order). A run whose trajectory does
/// not overlap its ground truth gets a note instead of metrics.
ReportRuns prepare_runs(std::vector<RunRecord> records);

/// The x label of every plot over time (ReportRuns::time_origin is 0).
inline constexpr const char* kTimeAxisLabel = "time since the first frame [s]";

/// The colour of the ground truth in every plot.
inline constexpr const char* kGroundTruthColour = "#222222";
/// ekf-fr-lc's optimized trajectory (trajectory_optimized.txt) on the trajectory views.
inline constexpr const char* kOptimizedColour = "#8c8c8c";

/// A qualitative palette (Tableau 10), cycled.
std::string palette_colour(std::size_t index);

}  // namespace ekfslam::report
