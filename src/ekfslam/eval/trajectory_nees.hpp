#pragma once
// The NEES of a run's poses against ground truth (SPEC §9), where the estimator reported a
// covariance (io/pose_covariance_file.hpp): for every estimated pose associated with a
// ground-truth pose (eval/association.hpp) and carrying a covariance, eᵀ Σ⁻¹ e in the 6
// minimal coordinates, and separately for the position (3) and the rotation (3).
//
// No alignment: the estimate must be expressed in the ground truth's frame, as ekfslam's
// estimators are (they start at the first ground-truth pose). The poses of one run are not
// independent draws, so the mean is not χ²(dof·n)/n; the fraction of poses inside the
// per-pose two-sided 95 % bounds of χ²(dof) is reported with it (≈ 95 % when consistent).

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "ekfslam/io/pose_covariance_file.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::eval {

struct NeesStats {
  double dof = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double lower = 0.0;            ///< χ²_dof(0.025)
  double upper = 0.0;            ///< χ²_dof(0.975)
  double inside_fraction = 0.0;  ///< of the poses with lower ≤ NEES ≤ upper
};

/// The NEES of one estimated pose.
struct PoseNeesSample {
  double timestamp = 0.0;  ///< the estimated pose's
  double pose = 0.0;       ///< 6 dof
  double position = 0.0;   ///< 3 dof
  double rotation = 0.0;   ///< 3 dof
};

struct TrajectoryNees {
  std::size_t poses = 0;    ///< associated poses with a positive-definite covariance
  std::size_t skipped = 0;  ///< associated poses whose covariance is not positive definite
  NeesStats pose;           ///< 6 dof
  NeesStats position;       ///< 3 dof
  NeesStats rotation;       ///< 3 dof
};

struct PoseNeesSamples {
  std::vector<PoseNeesSample> samples;  ///< in ground-truth order
  std::size_t skipped = 0;              ///< associated poses whose covariance is not PD
};

/// For every pose of `est`, the index of its covariance in `covariances`, if any. Throws
/// InputError when a covariance's timestamp matches no pose of `est` (|dt| < 1 µs: the file
/// belongs to another run).
std::vector<std::optional<std::size_t>> covariance_of_each_pose(
    const io::Trajectory& est, const io::PoseCovariances& covariances);

/// The NEES of every associated pose with a positive-definite covariance, and the number of
/// those whose covariance is not. Throws InputError when a covariance's timestamp matches no
/// pose of `est` (|dt| < 1 µs: the file belongs to another run) or fewer than 3 poses were
/// associated with `gt`.
PoseNeesSamples pose_nees_samples(const io::Trajectory& gt, const io::Trajectory& est,
                                  const io::PoseCovariances& covariances, double max_dt_s = 0.02);

/// The statistics of pose_nees_samples(); all NaN when no pose counts. Throws as it does.
TrajectoryNees evaluate_nees(const io::Trajectory& gt, const io::Trajectory& est,
                             const io::PoseCovariances& covariances, double max_dt_s = 0.02);

/// {"poses", "skipped", "pose": {...}, "position": {...}, "rotation": {...}}, each with the
/// NeesStats field names (NaN as null).
nlohmann::json to_json(const TrajectoryNees& nees);

}  // namespace ekfslam::eval
