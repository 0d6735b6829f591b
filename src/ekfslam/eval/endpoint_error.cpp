#include "ekfslam/eval/endpoint_error.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose.hpp"

namespace ekfslam::eval {
namespace {

double percent(double error_m, double length_m) {
  return length_m > 0.0 ? 100.0 * error_m / length_m : std::numeric_limits<double>::quiet_NaN();
}

// Path length of the poses of `trajectory` stamped in [t0, t1], in time order.
double path_length_between(const io::Trajectory& trajectory, double t0, double t1) {
  io::Trajectory span;
  std::copy_if(trajectory.begin(), trajectory.end(), std::back_inserter(span),
               [&](const io::StampedPose& p) { return p.timestamp >= t0 && p.timestamp <= t1; });
  std::stable_sort(
      span.begin(), span.end(),
      [](const io::StampedPose& a, const io::StampedPose& b) { return a.timestamp < b.timestamp; });
  return io::path_length(span);
}

}  // namespace

EndpointError compute_endpoint_error(const io::Trajectory& gt, const io::Trajectory& est,
                                     const std::vector<IndexPair>& pairs) {
  require_overlap(gt, est, pairs);
  const auto by_est_stamp = [&](const IndexPair& a, const IndexPair& b) {
    return est.at(a.est).timestamp < est.at(b.est).timestamp;
  };
  const auto [first, last] = std::minmax_element(pairs.begin(), pairs.end(), by_est_stamp);
  const core::Pose& gt_first = gt.at(first->gt).T_world_cam;
  const core::Pose& est_first = est.at(first->est).T_world_cam;
  // Both end positions in the frame of their own first pose.
  const Vec3 p_gt = core::inverse(gt_first).transform(gt.at(last->gt).T_world_cam.t);
  const Vec3 p_est = core::inverse(est_first).transform(est.at(last->est).T_world_cam.t);

  EndpointError result;
  result.error_m = (p_est - p_gt).norm();
  result.length_m = path_length_between(gt, gt.at(first->gt).timestamp, gt.at(last->gt).timestamp);
  result.epen_pct = percent(result.error_m, result.length_m);
  return result;
}

EndpointError compute_loop_closure_error(const io::Trajectory& est) {
  if (est.size() < 2) {
    throw InputError("the loop-closure error needs a trajectory of at least 2 poses, got " +
                     std::to_string(est.size()));
  }
  EndpointError result;
  result.error_m = (est.back().T_world_cam.t - est.front().T_world_cam.t).norm();
  result.length_m = io::path_length(est);
  result.epen_pct = percent(result.error_m, result.length_m);
  return result;
}

}  // namespace ekfslam::eval
