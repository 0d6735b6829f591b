#pragma once
// Pairing the poses of two trajectories by timestamp, as the TUM RGB-D benchmark's
// associate.py does.

#include <cstddef>
#include <vector>

#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

/// One associated pair: indices into the ground-truth and the estimated trajectory.
struct IndexPair {
  std::size_t gt = 0;
  std::size_t est = 0;
};

/// Pairs every ground-truth pose with the estimated pose nearest in time, when
/// |t_gt − t_est| < max_dt_s. Greedy on the smallest |dt| first (ties: earlier ground
/// truth, then earlier estimate), each pose used at most once; the result is sorted by the
/// ground-truth timestamp. The inputs need not be sorted. Throws ConfigError when max_dt_s
/// is not a positive finite number.
std::vector<IndexPair> associate(const io::Trajectory& gt, const io::Trajectory& est,
                                 double max_dt_s = 0.02);

/// Throws InputError when fewer than `min_pairs` pairs were associated, naming the time
/// ranges of both trajectories (the usual cause: they do not overlap in time).
void require_overlap(const io::Trajectory& gt, const io::Trajectory& est,
                     const std::vector<IndexPair>& pairs, std::size_t min_pairs = 3);

}  // namespace ekfslam::eval
