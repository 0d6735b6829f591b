#include "ekfslam/benchmark/job_runner.hpp"

#include <algorithm>
#include <exception>
#include <mutex>

#include "ekfslam/benchmark/parallel_for.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/methods/loop_methods.hpp"
#include "ekfslam/methods/methods.hpp"
#include "ekfslam/pipeline/run_writer.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

std::vector<Job> plan_jobs(std::size_t sequences, const std::vector<std::string>& methods,
                           std::size_t runs) {
  require_config(runs >= 1, "benchmark runs", ">= 1", static_cast<double>(runs));
  std::vector<bool> seeded;
  for (const std::string& method : methods) {
    seeded.push_back(methods::method_uses_seed(method));  // throws for an unknown one
  }
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < sequences; ++s) {
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (!seeded[m]) {
        jobs.push_back({s, methods[m], std::nullopt});
        continue;
      }
      for (std::uint64_t seed = 0; seed < runs; ++seed) {
        jobs.push_back({s, methods[m], seed});
      }
    }
  }
  return jobs;
}

fs::path run_dir(const fs::path& runs_dir, const Sequence& sequence, const Job& job) {
  const std::string leaf = job.seed ? job.method + "-seed" + std::to_string(*job.seed) : job.method;
  return runs_dir / fs::path(sequence.name) / leaf;
}

JobResult run_job(const Sequence& sequence, const Job& job, const RunnerOptions& options) {
  JobResult result;
  result.job = job;
  result.run_dir = run_dir(options.runs_dir, sequence, job);
  const core::TimePoint start = core::now();
  try {
    const config::Config& cfg = options.config;
    const auto dataset = io::open_dataset(sequence.path, cfg.dataset);
    const pipeline::FrameRange all;
    const core::Pose T0 = pipeline::initial_pose(*dataset, all.begin, cfg.method.pipeline);
    const auto estimator =
        methods::make_estimator(job.method, cfg.method, T0, job.seed.value_or(0));
    pipeline::RunWriter writer(result.run_dir);
    methods::start_method_outputs(*estimator, result.run_dir);  // ekf-fr-lc: loops.jsonl
    result.summary = pipeline::run_sequence(*dataset, *estimator, all, writer);
    nlohmann::json extra = pipeline::dataset_provenance(*dataset);  // for `ekfslam report`
    extra["seed"] = job.seed ? nlohmann::json(*job.seed) : nlohmann::json(nullptr);
    extra["threads"] = 1;
    extra["config"] = config::config_to_json(cfg);
    if (nlohmann::json loop = methods::write_method_outputs(*estimator, result.run_dir);
        !loop.is_null()) {
      extra["loop"] = loop;  // ekf-fr-lc: trajectory_optimized.txt, loops.jsonl, graph.g2o
    }
    writer.finish(result.summary, extra);
    if (dataset->ground_truth()) {
      result.metrics =
          eval::evaluate_trajectory(*dataset->ground_truth(), writer.trajectory(), options.eval);
      if (!writer.pose_covariances().empty()) {
        result.nees = eval::evaluate_nees(*dataset->ground_truth(), writer.trajectory(),
                                          writer.pose_covariances(), options.eval.max_dt_s);
        result.jumps = eval::count_jumps(*dataset->ground_truth(), writer.trajectory(),
                                         writer.pose_covariances(), options.eval.max_dt_s);
      }
    }
    result.loop = eval::evaluate_loop(writer.trajectory());
    if (const std::optional<io::Trajectory> optimized = methods::optimized_trajectory(*estimator)) {
      if (dataset->ground_truth()) {
        result.optimized_metrics =
            eval::evaluate_trajectory(*dataset->ground_truth(), *optimized, options.eval);
      }
      result.optimized_loop = eval::evaluate_loop(*optimized);
    }
  } catch (const std::exception& e) {
    // A failed job must not stop the others; its message goes into the tables.
    result.error = e.what();
  }
  result.wall_s = core::ms_since(start) / 1000.0;
  return result;
}

std::vector<JobResult> run_jobs(const std::vector<Sequence>& sequences,
                                const std::vector<Job>& jobs, const RunnerOptions& options,
                                const JobCallback& on_finished) {
  require_config(options.parallel_jobs >= 1, "benchmark parallel jobs", ">= 1",
                 static_cast<double>(options.parallel_jobs));
  for (const Job& job : jobs) {
    if (job.sequence >= sequences.size()) {
      throw std::out_of_range("benchmark job for sequence " + std::to_string(job.sequence) +
                              " of " + std::to_string(sequences.size()));
    }
  }
  std::vector<JobResult> results(jobs.size());
  std::size_t finished = 0;
  std::mutex report;
  parallel_for(jobs.size(), options.parallel_jobs, [&](std::size_t i) {
    results[i] = run_job(sequences[jobs[i].sequence], jobs[i], options);
    const std::lock_guard<std::mutex> lock(report);
    ++finished;
    if (on_finished) {
      on_finished(sequences[jobs[i].sequence], results[i], finished, jobs.size());
    }
  });
  return results;
}

}  // namespace ekfslam::benchmark
