#pragma once
// A benchmark is a list of jobs (sequence × method × seed), each run on its own into one
// result record.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/eval/jump_count.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/eval/trajectory_nees.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"

namespace ekfslam::benchmark {

struct Job {
  std::size_t sequence = 0;  ///< index into the benchmark's sequences
  std::string method;
  /// The seed of a method with randomness; std::nullopt for a deterministic one.
  std::optional<std::uint64_t> seed;
};

/// For each sequence, each method: seeds 0 … runs−1 when the method uses a seed, else one
/// job. Throws ConfigError for an unknown method or runs = 0.
std::vector<Job> plan_jobs(std::size_t sequences, const std::vector<std::string>& methods,
                           std::size_t runs);

struct JobResult {
  Job job;
  /// Why the job produced no result (an exception's message); empty when it ran.
  std::string error;
  pipeline::RunSummary summary;
  /// Against the sequence's ground truth, when it has one.
  std::optional<eval::TrajectoryMetrics> metrics;
  /// The NEES of the poses against the ground truth, when it has one and the method reports
  /// pose covariances.
  std::optional<eval::TrajectoryNees> nees;
  /// The steps whose motion exceeds the truth's by more than 5 σ of the reported
  /// covariance (eval/jump_count.hpp), with the same ground truth and covariances as nees.
  std::optional<eval::JumpCount> jumps;
  /// The estimate alone: |last − first| and its own length.
  eval::LoopMetrics loop;
  /// A loop-closing method's optimized trajectory (ekf-fr-lc: trajectory_optimized.txt): its
  /// metrics against the ground truth (when there is one) and its loop gap. aggregate()
  /// reports them as a row of their own, `<method> (optimized)`, without NEES or jumps (the
  /// optimized poses have no covariance).
  std::optional<eval::TrajectoryMetrics> optimized_metrics;
  std::optional<eval::LoopMetrics> optimized_loop;
  double wall_s = 0.0;            ///< the job's whole time: loading, running, evaluating, writing
  std::filesystem::path run_dir;  ///< trajectory.txt, log.jsonl, summary.json

  bool ok() const { return error.empty(); }
};

}  // namespace ekfslam::benchmark
