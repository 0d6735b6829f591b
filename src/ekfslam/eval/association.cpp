#include "ekfslam/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <tuple>

#include "ekfslam/core/error.hpp"

namespace ekfslam::eval {
namespace {

struct Candidate {
  double dt = 0.0;
  std::size_t gt = 0;
  std::size_t est = 0;
};

// Indices of a trajectory in time order (stable for equal stamps).
std::vector<std::size_t> time_order(const io::Trajectory& trajectory) {
  std::vector<std::size_t> order(trajectory.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return trajectory[a].timestamp < trajectory[b].timestamp;
  });
  return order;
}

std::string time_range(const io::Trajectory& trajectory) {
  if (trajectory.empty()) {
    return "no poses";
  }
  const auto [lo, hi] = std::minmax_element(
      trajectory.begin(), trajectory.end(),
      [](const io::StampedPose& a, const io::StampedPose& b) { return a.timestamp < b.timestamp; });
  char text[128];
  std::snprintf(text, sizeof text, "%zu poses, %.6f .. %.6f s", trajectory.size(), lo->timestamp,
                hi->timestamp);
  return text;
}

}  // namespace

std::vector<IndexPair> associate(const io::Trajectory& gt, const io::Trajectory& est,
                                 double max_dt_s) {
  if (!std::isfinite(max_dt_s) || max_dt_s <= 0.0) {
    throw ConfigError(
        "the maximum time difference for associating poses must be a positive "
        "number of seconds, got " +
        std::to_string(max_dt_s));
  }
  const std::vector<std::size_t> est_order = time_order(est);
  // All (gt, est) candidates closer than max_dt_s; a binary search per ground-truth pose
  // finds the window instead of trying every pair as associate.py does.
  std::vector<Candidate> candidates;
  for (std::size_t g = 0; g < gt.size(); ++g) {
    const double t = gt[g].timestamp;
    auto it =
        std::lower_bound(est_order.begin(), est_order.end(), t - max_dt_s,
                         [&](std::size_t e, double value) { return est[e].timestamp < value; });
    for (; it != est_order.end() && est[*it].timestamp <= t + max_dt_s; ++it) {
      const double dt = std::abs(est[*it].timestamp - t);
      if (dt < max_dt_s) {
        candidates.push_back({dt, g, *it});
      }
    }
  }
  const auto by_dt = [&](const Candidate& a, const Candidate& b) {
    return std::tuple(a.dt, gt[a.gt].timestamp, a.gt, est[a.est].timestamp, a.est) <
           std::tuple(b.dt, gt[b.gt].timestamp, b.gt, est[b.est].timestamp, b.est);
  };
  std::sort(candidates.begin(), candidates.end(), by_dt);

  std::vector<bool> gt_used(gt.size(), false);
  std::vector<bool> est_used(est.size(), false);
  std::vector<IndexPair> pairs;
  for (const Candidate& c : candidates) {
    if (!gt_used[c.gt] && !est_used[c.est]) {
      gt_used[c.gt] = true;
      est_used[c.est] = true;
      pairs.push_back({c.gt, c.est});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [&](const IndexPair& a, const IndexPair& b) {
    return std::tuple(gt[a.gt].timestamp, a.gt) < std::tuple(gt[b.gt].timestamp, b.gt);
  });
  return pairs;
}

void require_overlap(const io::Trajectory& gt, const io::Trajectory& est,
                     const std::vector<IndexPair>& pairs, std::size_t min_pairs) {
  if (pairs.size() >= min_pairs) {
    return;
  }
  throw InputError("only " + std::to_string(pairs.size()) +
                   " pose pairs could be associated by timestamp (at least " +
                   std::to_string(min_pairs) +
                   " are needed): the timestamps of the two trajectories do not overlap "
                   "(ground truth: " +
                   time_range(gt) + "; estimate: " + time_range(est) +
                   "); check that both are stamped with the same clock, in seconds");
}

}  // namespace ekfslam::eval
