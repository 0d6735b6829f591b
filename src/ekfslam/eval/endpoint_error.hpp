#pragma once
// Endpoint position error norm (EPEN, SPEC §9): the final position error of a run as a
// percentage of the distance travelled.

#include <vector>

#include "ekfslam/eval/association.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct EndpointError {
  double error_m = 0.0;   ///< the endpoint position error [m]
  double length_m = 0.0;  ///< the path length it is divided by [m]
  double epen_pct = 0.0;  ///< 100 · error_m / length_m; NaN when length_m is 0
};

/// With ground truth. f and l are the associated pairs with the earliest and the latest
/// estimate stamp. The estimate is moved rigidly so that its pose at f coincides with the
/// ground truth's (a no-op when it starts at the ground-truth pose, as ekfslam's estimators
/// do): error_m = |gt_f⁻¹(p_gt,l) − est_f⁻¹(p_est,l)|, i.e. |p_est,l − p_gt,l| after that
/// move. length_m is the path length of the ground truth from its pose at f to its pose
/// at l (every ground-truth pose in that time span, in time order). Throws InputError (via
/// require_overlap) for fewer than 3 pairs.
EndpointError compute_endpoint_error(const io::Trajectory& gt, const io::Trajectory& est,
                                     const std::vector<IndexPair>& pairs);

/// Without ground truth, for a loop that returns to its start (the paper's definition):
/// error_m = |p_last − p_first| of the estimate, length_m = io::path_length(est) (the poses
/// in stored order). Throws InputError for fewer than 2 poses.
EndpointError compute_loop_closure_error(const io::Trajectory& est);

}  // namespace ekfslam::eval
