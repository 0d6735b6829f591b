#pragma once
// Runs benchmark jobs, several at once on worker threads. Each job opens its own dataset
// and estimator, so jobs share nothing but the read-only options. Keep every estimator on
// one thread (cv::setNumThreads(1) in the caller) so that ms/frame compare across methods.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "ekfslam/benchmark/job.hpp"
#include "ekfslam/benchmark/sequences.hpp"
#include "ekfslam/config/config.hpp"

namespace ekfslam::benchmark {

struct RunnerOptions {
  config::Config config;  ///< the dataset options and every method's configuration
  eval::EvalOptions eval;
  std::size_t parallel_jobs = 2;
  /// Each job writes its run into runs_dir/<sequence>/<method>[-seed<N>].
  std::filesystem::path runs_dir;
};

/// Told about each finished job and its sequence (from the worker that ran it, one call at
/// a time; it must not throw).
using JobCallback = std::function<void(const Sequence& sequence, const JobResult& result,
                                       std::size_t finished, std::size_t total)>;

/// The folder of a job's run under `runs_dir`.
std::filesystem::path run_dir(const std::filesystem::path& runs_dir, const Sequence& sequence,
                              const Job& job);

/// Runs one job. Never throws for a failing run: the error is the result's.
JobResult run_job(const Sequence& sequence, const Job& job, const RunnerOptions& options);

/// Runs every job on options.parallel_jobs workers; results in the order of `jobs`.
/// Throws ConfigError when parallel_jobs is 0.
std::vector<JobResult> run_jobs(const std::vector<Sequence>& sequences,
                                const std::vector<Job>& jobs, const RunnerOptions& options,
                                const JobCallback& on_finished = {});

}  // namespace ekfslam::benchmark
