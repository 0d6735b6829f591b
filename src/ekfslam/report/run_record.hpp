#pragma once
// What `ekfslam run ... --out DIR` wrote, read back for the report: summary.json,
// log.jsonl (one JSON object per frame, see pipeline/run_writer.hpp), trajectory.txt and,
// where the method wrote them, pose_covariance.txt, loops.jsonl (ekf-fr-lc's loop
// candidates, docs/loop_closure.md) and trajectory_optimized.txt, plus the ground truth the run
// names (or one given instead).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/types.hpp"
#include "ekfslam/io/pose_covariance_file.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::report {

/// One processed frame of the log (frame_error lines are counted, not kept).
struct RunStep {
  std::size_t index = 0;
  double timestamp = 0.0;
  bool vro_failed = false;
  double ms_total = 0.0;
  // EKF methods only (has_filter):
  bool has_filter = false;
  bool consistency_tested = false;
  std::size_t stable_features = 0;
  double pass_ratio = 1.0;
  bool reset = false;
  std::string reset_reason;
  std::vector<double> stable_nis;  ///< time-averaged NIS of each stable feature
};

/// A loop candidate of loops.jsonl and what became of it.
struct LoopRecord {
  std::size_t earlier_step = 0;  ///< indices of the processed steps (trajectory.txt's lines)
  std::size_t later_step = 0;
  std::size_t matches = 0;
  std::size_t inliers = 0;
  double inlier_rms_m = 0.0;
  double nis = 0.0;
  bool accepted = false;
  std::string reason;  ///< "accepted", "too_few_matches", "ransac", ...
};

struct RunRecord {
  std::filesystem::path dir;
  std::string name;  ///< the folder's name
  std::string method;
  nlohmann::json summary;  ///< summary.json as written
  std::vector<RunStep> steps;
  std::size_t frame_errors = 0;  ///< log lines of frames that could not be read
  io::Trajectory trajectory;
  io::PoseCovariances pose_covariances;          ///< empty: the method wrote none
  std::optional<std::vector<LoopRecord>> loops;  ///< none: the method closes no loops
  /// trajectory_optimized.txt (ekf-fr-lc: every step after the run's pose-graph solves);
  /// none when the method wrote none.
  std::optional<io::Trajectory> optimized_trajectory;
  std::filesystem::path ground_truth_file;  ///< empty: no ground truth
  std::optional<io::Trajectory> ground_truth;
  /// Why the run has no ground truth although one was named (a file that is gone), or "".
  std::string ground_truth_note;

  /// Whether any step carries EKF diagnostics.
  bool has_filter() const;
};

/// The positions (trajectory.txt) of the earlier and the later step of every accepted loop,
/// in the order of loops.jsonl; a loop naming a step beyond the trajectory is left out.
std::vector<std::pair<Vec3, Vec3>> accepted_loop_positions(const RunRecord& run);

/// Reads the run folder `dir`. The ground truth is `ground_truth_file` when given (throws
/// InputError when it cannot be read), else the file summary.json names as "ground_truth"
/// when it still exists (else ground_truth_note says it is gone). Throws InputError naming
/// the file (and line of log.jsonl) when one of the three files is missing or malformed, or
/// when loops.jsonl is there and malformed.
RunRecord read_run(const std::filesystem::path& dir,
                   const std::optional<std::filesystem::path>& ground_truth_file = std::nullopt);

}  // namespace ekfslam::report
