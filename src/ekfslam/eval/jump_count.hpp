#pragma once
// Jumps: steps where the estimate moves further than the truth by more than the method's
// own reported uncertainty allows (docs/metrics.md, "Jump count"). Between consecutive
// associated poses k − 1, k (in time order, pose k with a reported covariance Σ_k):
//
//   translation jump:  ‖t_k − t_{k−1}‖ − ‖t*_k − t*_{k−1}‖ > n · sqrt(λ_max(Σ_k,pos))
//   rotation jump:     ∠(q_{k−1}, q_k) − ∠(q*_{k−1}, q*_k) > n · sqrt(λ_max(Σ_k,rot))
//
// with t, q the estimate, t*, q* the ground truth, ∠ the rotation angle between two
// orientations, Σ_k,pos and Σ_k,rot the 3×3 position and rotation-vector blocks of the
// 6×6 minimal covariance of pose_covariance.txt (io/pose_covariance_file.hpp) and n = 5.
// A step is a jump when either test fires. Step lengths and angles do not depend on the
// world frame, so no alignment is needed.

#include <cstddef>
#include <nlohmann/json_fwd.hpp>

#include "ekfslam/io/pose_covariance_file.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct JumpCount {
  double sigmas = 0.0;                  ///< n
  std::size_t steps = 0;                ///< steps checked (pose k associated, with a Σ_k)
  std::size_t jumps = 0;                ///< steps with a translation or a rotation jump
  std::size_t translation_jumps = 0;    ///< steps whose translation test fired
  std::size_t rotation_jumps = 0;       ///< steps whose rotation test fired
  double max_translation_excess = 0.0;  ///< the largest excess over the truth, in units of σ
  double max_rotation_excess = 0.0;
};

/// Counts the jumps of `est` against `gt` (associated within max_dt_s) with the
/// covariances the run reported. Throws InputError as pose_nees_samples() does (a
/// covariance of another run, fewer than 3 associated poses).
[[nodiscard]] JumpCount count_jumps(const io::Trajectory& gt, const io::Trajectory& est,
                                    const io::PoseCovariances& covariances, double max_dt_s = 0.02,
                                    double sigmas = 5.0);

/// {"sigmas", "steps", "jumps", "translation_jumps", "rotation_jumps",
///  "max_translation_excess", "max_rotation_excess"}.
nlohmann::json to_json(const JumpCount& jumps);

}  // namespace ekfslam::eval
