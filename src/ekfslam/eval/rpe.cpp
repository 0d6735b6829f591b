#include "ekfslam/eval/rpe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose.hpp"

namespace ekfslam::eval {
namespace {

void check_options(const RpeOptions& options) {
  if (!std::isfinite(options.delta_s) || options.delta_s <= 0.0) {
    throw ConfigError("the RPE time delta must be a positive number of seconds, got " +
                      std::to_string(options.delta_s));
  }
  if (!std::isfinite(options.delta_tolerance_s) || options.delta_tolerance_s < 0.0 ||
      options.delta_tolerance_s >= options.delta_s) {
    throw ConfigError("the RPE delta tolerance must be in [0, delta) = [0, " +
                      std::to_string(options.delta_s) + ") s, got " +
                      std::to_string(options.delta_tolerance_s));
  }
}

// T_i⁻¹ T_j: the motion from pose i to pose j, in the frame of pose i.
core::Pose relative(const core::Pose& T_world_i, const core::Pose& T_world_j) {
  return core::compose(core::inverse(T_world_i), T_world_j);
}

}  // namespace

RpeResult compute_rpe(const io::Trajectory& gt, const io::Trajectory& est,
                      const std::vector<IndexPair>& pairs, const RpeOptions& options) {
  check_options(options);
  require_overlap(gt, est, pairs);

  // Pair positions in time order of the estimate's stamps, and those stamps.
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto stamp = [&](std::size_t k) { return est.at(pairs[k].est).timestamp; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return stamp(a) < stamp(b); });
  std::vector<double> stamps(order.size());
  std::transform(order.begin(), order.end(), stamps.begin(), stamp);

  RpeResult result;
  std::vector<double> trans;
  std::vector<double> rot;
  double rot_dot = 0.0, rot_true = 0.0, trans_dot = 0.0, trans_true = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const double target = stamps[i] + options.delta_s;
    const auto upper = std::lower_bound(stamps.begin(), stamps.end(), target);
    std::size_t j = static_cast<std::size_t>(upper - stamps.begin());
    if (j == stamps.size() || (j > 0 && target - stamps[j - 1] <= stamps[j] - target)) {
      --j;  // the earlier neighbour is nearer (or as near)
    }
    const double dt = stamps[j] - stamps[i];
    if (j <= i || std::abs(dt - options.delta_s) > options.delta_tolerance_s) {
      continue;
    }
    const IndexPair& a = pairs[order[i]];
    const IndexPair& b = pairs[order[j]];
    const core::Pose gt_motion = relative(gt.at(a.gt).T_world_cam, gt.at(b.gt).T_world_cam);
    const core::Pose est_motion = relative(est.at(a.est).T_world_cam, est.at(b.est).T_world_cam);
    const core::Pose E = core::compose(core::inverse(gt_motion), est_motion);

    RpeSegment segment;
    segment.from = order[i];
    segment.to = order[j];
    segment.dt_s = dt;
    segment.trans_m_per_s = E.t.norm() / dt;
    segment.rot_deg_per_s = core::rotation_vector(E.q).norm() * 180.0 / std::numbers::pi / dt;
    const Vec3 true_rotation = core::rotation_vector(gt_motion.q);
    rot_dot += core::rotation_vector(est_motion.q).dot(true_rotation);
    rot_true += true_rotation.squaredNorm();
    trans_dot += est_motion.t.dot(gt_motion.t);
    trans_true += gt_motion.t.squaredNorm();
    trans.push_back(segment.trans_m_per_s);
    rot.push_back(segment.rot_deg_per_s);
    result.segments.push_back(segment);
  }
  result.trans_m_per_s = summarize(trans);
  result.rot_deg_per_s = summarize(rot);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  result.rot_gain = rot_true > 0.0 ? rot_dot / rot_true : kNaN;
  result.trans_gain = trans_true > 0.0 ? trans_dot / trans_true : kNaN;
  return result;
}

}  // namespace ekfslam::eval
