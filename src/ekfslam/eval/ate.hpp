#pragma once
// Absolute trajectory error (ATE) as the TUM RGB-D benchmark's evaluate_ate.py computes it.

#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/eval/association.hpp"
#include "ekfslam/eval/error_stats.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct AteResult {
  /// The rigid transform (no scale) that best maps the estimated positions of the pairs
  /// onto the ground-truth ones in the least-squares sense: p_gt ≈ T_gt_est(p_est).
  core::Pose T_gt_est;
  /// True when the estimated or the ground-truth positions are (nearly) collinear or
  /// coincident, so that the rotation about their line is not determined; the rotation
  /// then is one of the equally good ones (the errors are still the minimal ones).
  bool alignment_degenerate = false;
  std::vector<double> errors_m;  ///< |p_gt − T_gt_est(p_est)| per pair, in pair order [m]
  ErrorStats stats;              ///< of errors_m [m]
};

/// ATE of `est` against `gt` over the associated `pairs` (finite poses expected). Throws
/// InputError (via require_overlap) for fewer than 3 pairs.
AteResult compute_ate(const io::Trajectory& gt, const io::Trajectory& est,
                      const std::vector<IndexPair>& pairs);

}  // namespace ekfslam::eval
