#include "ekfslam/benchmark/suite.hpp"

#include "ekfslam/benchmark/paper_table1.hpp"
#include "ekfslam/benchmark/stress_suite.hpp"
#include "ekfslam/benchmark/tables.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/io/output_folder.hpp"
#include "ekfslam/methods/methods.hpp"

namespace ekfslam::benchmark {

namespace fs = std::filesystem;

namespace {

// Runs the planned jobs into out_dir/runs and fills the rest of the report.
void run_and_summarize(SuiteReport& report, const JobCallback& on_finished) {
  const SuiteOptions& o = report.options;
  RunnerOptions runner;
  runner.config = o.config;
  runner.eval.max_dt_s = o.config.method.pipeline.max_time_difference_s;
  runner.parallel_jobs = o.parallel_jobs;
  runner.runs_dir = o.out_dir / "runs";
  if (o.on_jobs_planned) {
    o.on_jobs_planned(report.jobs.size());
  }
  const core::TimePoint start = core::now();
  report.results = run_jobs(report.sequences, report.jobs, runner, on_finished);
  report.wall_s = core::ms_since(start) / 1000.0;
  report.rows = aggregate(report.sequences, report.results);
}

// Suite `real`: every dataset under --data, every method.
SuiteReport run_real_suite(SuiteReport report, const JobCallback& on_finished) {
  const SuiteOptions& o = report.options;
  if (o.data_dir.empty()) {
    throw ConfigError("the real suite needs --data DIR: the folder that holds the sequences");
  }
  report.sequences = find_sequences(o.data_dir, o.search);
  report.jobs = plan_jobs(report.sequences.size(), o.methods, o.runs);
  io::create_output_folder(o.out_dir);
  run_and_summarize(report, on_finished);
  report.files = write_tables(report);
  return report;
}

// Suite `paper-table1`: the paper's eight loops, simulated into out_dir/data, with vro, ekf
// and ekf-fr by default.
SuiteReport run_paper_table1_suite(SuiteReport report, const JobCallback& on_finished) {
  const SuiteOptions& o = report.options;
  io::create_output_folder(o.out_dir);
  report.sequences = simulate_paper_sequences(o.out_dir / "data", o.simulation, o.parallel_jobs);
  report.jobs = plan_jobs(report.sequences.size(), o.methods, o.runs);
  run_and_summarize(report, on_finished);
  report.files = write_tables(report);
  return report;
}

// Suite `stress`: simulated stress sequences, and those derived from --data when given.
SuiteReport run_stress_suite(SuiteReport report, const JobCallback& on_finished) {
  const SuiteOptions& o = report.options;
  io::create_output_folder(o.out_dir);
  report.sequences = prepare_stress_sequences(o.data_dir, o.out_dir / "data", o.simulation,
                                              o.parallel_jobs, report.notes);
  report.jobs = plan_jobs(report.sequences.size(), o.methods, o.runs);
  run_and_summarize(report, on_finished);
  report.files = write_tables(report);
  return report;
}

}  // namespace

std::vector<std::string> suite_names() {
  return {"real", "paper-table1", "stress"};
}

std::vector<std::string> default_methods(const std::string& suite) {
  return suite == "paper-table1" ? paper_table1_methods() : methods::method_names();
}

SuiteReport run_suite(const std::string& suite, SuiteOptions options,
                      const JobCallback& on_finished) {
  if (options.methods.empty()) {
    options.methods = default_methods(suite);
  }
  for (const std::string& method : options.methods) {
    (void)methods::method_uses_seed(method);  // throws ConfigError naming the known methods
  }
  require_config(options.runs >= 1, "--runs", ">= 1", static_cast<double>(options.runs));
  require_config(options.parallel_jobs >= 1, "--jobs", ">= 1",
                 static_cast<double>(options.parallel_jobs));
  if (options.out_dir.empty()) {
    throw ConfigError("the benchmark needs --out DIR for its tables and runs");
  }
  options.search.dataset = options.config.dataset;
  SuiteReport report;
  report.suite = suite;
  report.options = options;
  if (suite == "real") {
    return run_real_suite(std::move(report), on_finished);
  }
  if (suite == "paper-table1") {
    return run_paper_table1_suite(std::move(report), on_finished);
  }
  if (suite == "stress") {
    return run_stress_suite(std::move(report), on_finished);
  }
  std::string known;
  for (const std::string& name : suite_names()) {
    known += (known.empty() ? "" : ", ") + name;
  }
  throw ConfigError("unknown benchmark suite '" + suite + "' (known: " + known + ")");
}

}  // namespace ekfslam::benchmark
