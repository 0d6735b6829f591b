#pragma once
// The results of a benchmark's jobs, one row per sequence × method: mean and standard
// deviation over its runs (the seeds of a method with randomness; one run otherwise).

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "ekfslam/benchmark/job.hpp"
#include "ekfslam/benchmark/sequences.hpp"

namespace ekfslam::benchmark {

/// Mean and sample standard deviation (n − 1) of the defined values; NaN when there are none
/// (std also when there is only one).
struct Statistic {
  std::size_t n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
};

/// Ignores NaN values.
Statistic statistic(const std::vector<double>& values);

struct MethodRow {
  std::size_t sequence = 0;
  std::string method;
  bool seeded = false;
  std::size_t runs = 0;         ///< jobs
  std::size_t failed_runs = 0;  ///< jobs that produced no result
  std::vector<std::string> errors;
  std::size_t frames = 0;  ///< per run
  Statistic ate_rmse_m;
  Statistic rpe_trans_m_per_s;
  Statistic rpe_rot_deg_per_s;
  Statistic epen_pct;          ///< loops only (Sequence::is_loop), length from the ground truth
  Statistic loop_gap_m;        ///< |last − first| of the estimate
  Statistic nees_median;       ///< median pose NEES of a run (6 dof), where it has covariances
  Statistic jumps;             ///< eval::JumpCount::jumps of a run, where it has covariances
  Statistic resets;            ///< EKF methods only
  Statistic failures;          ///< steps whose VRO / baseline odometry failed
  Statistic repeated_frames;   ///< steps whose frame repeated the previous one exactly
  Statistic ms_per_frame;      ///< wall time of Estimator::process
  Statistic cpu_ms_per_frame;  ///< its thread CPU time (not inflated by a busy machine)
  Statistic fps;               ///< 1000 / ms_per_frame
};

/// The name of the row of a method's optimized trajectory: "ekf-fr-lc (optimized)".
std::string optimized_row_name(const std::string& method);

/// One row per (sequence, method) in the order the jobs first name them; a method whose
/// results carry an optimized trajectory gets a second row, optimized_row_name(method),
/// right after its own (its trajectory metrics; resets, failures and timing as the run's).
std::vector<MethodRow> aggregate(const std::vector<Sequence>& sequences,
                                 const std::vector<JobResult>& results);

/// The row of `method` on sequence `sequence`; nullptr when there is none.
const MethodRow* find_row(const std::vector<MethodRow>& rows, std::size_t sequence,
                          const std::string& method);

/// The mean of `field` in `row`; NaN when there is no row.
double mean_of(const MethodRow* row, const Statistic MethodRow::*field);

}  // namespace ekfslam::benchmark
