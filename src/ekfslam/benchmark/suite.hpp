#pragma once
// Benchmark suites: what to run (sequences × methods × seeds) and how to lay out the
// tables. A suite plans jobs, the generic runner (job_runner.hpp) runs them, aggregate()
// summarizes them and the writers (tables.hpp) write table.md, table.csv, results.json.
//
//   real          every dataset with ground truth (or without: timing and failures only)
//                 found under --data, every method
//   paper-table1  the paper's eight loops simulated (paper_table1.hpp), vro, ekf, ekf-fr
//   stress        low frame rates, low texture, fast turns, degraded images: simulated, and
//                 derived from a recorded TUM folder given as --data (stress_suite.hpp),
//                 every method
//
// A new suite adds its name to suite_names() and a branch to run_suite() that builds its
// sequences (recorded or simulated) and writes its tables.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/benchmark/aggregate.hpp"
#include "ekfslam/benchmark/job_runner.hpp"

namespace ekfslam::benchmark {

/// The suites `ekfslam benchmark --suite` accepts.
std::vector<std::string> suite_names();

/// The methods a suite runs when none are given: vro, ekf, ekf-fr for paper-table1, every
/// method (methods::method_names()) otherwise.
std::vector<std::string> default_methods(const std::string& suite);

/// What a simulated suite (paper-table1, stress) renders.
struct SimulatedSequences {
  std::vector<std::string> scenarios;     ///< empty: all of the suite's, in its order
  std::uint64_t sensor_seed = 0;          ///< the noise of the one rendering of each loop
  std::optional<std::size_t> max_frames;  ///< only the first N frames of each loop (tests)
};

struct SuiteOptions {
  std::filesystem::path data_dir;    ///< where the real suite looks for sequences
  std::vector<std::string> methods;  ///< empty: every method (methods::method_names())
  std::size_t runs = 3;              ///< seeds 0 … runs−1 of each method with randomness
  std::size_t parallel_jobs = 2;
  std::filesystem::path out_dir;  ///< the tables; the runs in out_dir/runs/
  config::Config config;
  SequenceSearch search;          ///< search.dataset is taken from config.dataset
  SimulatedSequences simulation;  ///< paper-table1, stress: rendered into out_dir/data/
  /// Told the number of jobs once they are planned, before the first starts (a progress
  /// line's total); optional.
  std::function<void(std::size_t jobs)> on_jobs_planned;
};

struct SuiteReport {
  std::string suite;
  SuiteOptions options;  ///< with the methods filled in
  std::vector<Sequence> sequences;
  std::vector<Job> jobs;
  std::vector<JobResult> results;  ///< one per job, same order
  std::vector<MethodRow> rows;
  std::vector<std::string> notes;            ///< what the suite skipped, and why
  double wall_s = 0.0;                       ///< running the jobs
  std::vector<std::filesystem::path> files;  ///< the tables written

  std::size_t failed_jobs() const;
};

/// Checks the options, plans, runs (telling `on_finished` about each job), aggregates and
/// writes the suite's tables into options.out_dir. Throws ConfigError for an unknown suite
/// or method, runs or parallel_jobs of 0, or a missing data folder; InputError for a data
/// folder without datasets or an out_dir that cannot be written. A failing job does not
/// throw: it is a row's failed run.
SuiteReport run_suite(const std::string& suite, SuiteOptions options,
                      const JobCallback& on_finished = {});

}  // namespace ekfslam::benchmark
