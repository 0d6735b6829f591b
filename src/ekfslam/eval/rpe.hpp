#pragma once
// Relative pose error (RPE) over a fixed time delta, as the TUM RGB-D benchmark's
// evaluate_rpe.py with `--fixed_delta --delta 1 --delta_unit s`, normalized per second.

#include <cstddef>
#include <vector>

#include "ekfslam/eval/association.hpp"
#include "ekfslam/eval/error_stats.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct RpeOptions {
  double delta_s = 1.0;  ///< the time delta between the two poses of an RPE pair [s]
  /// A pair (i, j) counts only when its actual delta t_j − t_i is within this of delta_s [s].
  double delta_tolerance_s = 0.1;
};

/// One RPE pair: positions in the associated-pair list, the actual delta and the errors.
struct RpeSegment {
  std::size_t from = 0;  ///< index into `pairs`
  std::size_t to = 0;    ///< index into `pairs`
  double dt_s = 0.0;     ///< t_est(to) − t_est(from)
  double trans_m_per_s = 0.0;
  double rot_deg_per_s = 0.0;
};

struct RpeResult {
  std::vector<RpeSegment> segments;  ///< in time order of `from`
  ErrorStats trans_m_per_s;          ///< of the translational errors [m/s]
  ErrorStats rot_deg_per_s;          ///< of the rotational errors [deg/s]
  /// How much of the true motion the estimate sees, over the segments: the least-squares
  /// gain g of the estimated relative motions onto the true ones, g = Σ e·t / Σ t·t with
  /// t, e the true and estimated rotation vectors (rot_gain) or translations (trans_gain)
  /// of Q_i⁻¹ Q_j and P_i⁻¹ P_j. 1 = as much motion as the truth; a systematic 0.9 is a scale
  /// error (a wrong focal length or depth scale, an odometry that stops short) rather than
  /// noise. NaN with no segment or no true motion.
  double rot_gain = 0.0;
  double trans_gain = 0.0;
};

/// For every associated pair i (in time order of the estimate's stamps), the pair j whose
/// estimate stamp is nearest to t_i + delta_s (ties: the earlier one), kept when
/// |(t_j − t_i) − delta_s| ≤ delta_tolerance_s. With Q = ground truth and P = estimate,
/// E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j); the errors are |trans(E)| / (t_j − t_i) and
/// angle(E) [deg] / (t_j − t_i). No segment fits (stats NaN) when the pairs span less than
/// delta_s − delta_tolerance_s. Throws InputError (via require_overlap) for fewer than 3
/// pairs and ConfigError for delta_s ≤ 0 or a tolerance outside [0, delta_s).
RpeResult compute_rpe(const io::Trajectory& gt, const io::Trajectory& est,
                      const std::vector<IndexPair>& pairs, const RpeOptions& options = {});

}  // namespace ekfslam::eval
