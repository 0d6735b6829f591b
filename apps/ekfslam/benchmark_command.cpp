// `ekfslam benchmark --suite real --data DIR [--methods LIST] [--runs N] [--jobs J] --out DIR`:
// runs every method on every sequence found under DIR and writes table.md, table.csv and
// results.json (src/ekfslam/benchmark/), and report/SEQUENCE.html (src/ekfslam/report/).
// `--suite paper-table1` simulates the paper's loops; `--suite stress` simulates hard
// sequences and derives more from the TUM folder --data names (docs/stress.md).

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ekfslam/benchmark/suite.hpp"
#include "ekfslam/benchmark/tables.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/report/html_report.hpp"
#include "progress_line.hpp"

namespace ekfslam::app {
namespace {

struct BenchmarkOptions {
  std::string suite = "real";
  std::string data;
  std::vector<std::string> methods;
  std::size_t runs = 0;  // 0: the suite's default (real and stress 3, paper-table1 10)
  std::size_t jobs = 2;
  std::vector<std::string> scenarios;
  std::size_t frames = 0;
  std::string config_file;
  std::string out;
  bool quiet = false;
};

void print_job(const benchmark::Sequence& sequence, const benchmark::JobResult& r,
               std::size_t finished, std::size_t total) {
  const std::string seed = r.job.seed ? " seed " + std::to_string(*r.job.seed) : "";
  std::printf("[%zu/%zu] %s %s%s: ", finished, total, sequence.name.c_str(), r.job.method.c_str(),
              seed.c_str());
  if (!r.ok()) {
    std::printf("failed: %s\n", r.error.c_str());
  } else {
    if (r.metrics) {
      std::printf("ATE %.4f m, ", r.metrics->ate_rmse_m);
    }
    std::printf("%.1f ms/frame (%.1f ms CPU), %zu failures (%.1f s)\n", r.summary.ms_per_frame,
                r.summary.cpu_ms_per_frame, r.summary.vro_failures, r.wall_s);
  }
  std::fflush(stdout);
}

/// One HTML report per sequence (`ekfslam report` of its runs): the first run of each method
/// that ran (seed 0, or the one run of a deterministic method), in the methods' order.
/// Returns the files written; a report that cannot be built is a warning, not a failure of
/// the benchmark, whose tables are already written.
std::vector<std::filesystem::path> write_sequence_reports(const benchmark::SuiteReport& report) {
  std::vector<std::filesystem::path> files;
  for (std::size_t s = 0; s < report.sequences.size(); ++s) {
    std::vector<std::filesystem::path> run_dirs;
    for (const auto& r : report.results) {
      if (r.job.sequence == s && r.ok() && r.job.seed.value_or(0) == 0) {
        run_dirs.push_back(r.run_dir);
      }
    }
    if (run_dirs.empty()) {
      continue;
    }
    const benchmark::Sequence& sequence = report.sequences[s];
    std::string file_name = sequence.name;
    std::replace(file_name.begin(), file_name.end(), '/', '_');
    const auto file = report.options.out_dir / "report" / (file_name + ".html");
    try {
      report::write_report(run_dirs, file, {.title = sequence.name + " — ekfslam benchmark"});
      files.push_back(file);
    } catch (const Error& e) {
      std::fprintf(stderr, "ekfslam: warning: no report of %s: %s\n", sequence.name.c_str(),
                   e.what());
    }
  }
  return files;
}

int run_benchmark(const BenchmarkOptions& opt) {
  // One OpenCV thread per estimator, so that ms/frame compare across methods; --jobs runs
  // independent jobs side by side instead.
  cv::setNumThreads(1);
  benchmark::SuiteOptions options;
  options.data_dir = opt.data;
  options.methods = opt.methods;
  options.runs = opt.runs > 0 ? opt.runs : (opt.suite == "paper-table1" ? 10 : 3);
  options.simulation.scenarios = opt.scenarios;
  if (opt.frames > 0) {
    options.simulation.max_frames = opt.frames;
  }
  options.parallel_jobs = opt.jobs;
  options.out_dir = opt.out;
  if (!opt.config_file.empty()) {
    options.config = config::load_config(opt.config_file);
  }
  // Runs done of total, under the lines of the finished runs (run_jobs calls back from its
  // workers one at a time; the line locks on its own too).
  std::optional<ProgressLine> progress;
  options.on_jobs_planned = [&](std::size_t jobs) {
    progress.emplace(progress_wanted(opt.quiet), "benchmark", "run", jobs);
    progress->update(0);
  };
  const benchmark::SuiteReport report = benchmark::run_suite(
      opt.suite, options,
      [&](const benchmark::Sequence& sequence, const benchmark::JobResult& result,
          std::size_t finished, std::size_t total) {
        if (!progress) {
          progress.emplace(progress_wanted(opt.quiet), "benchmark", "run", total);
        }
        progress->print_above(finished, [&] { print_job(sequence, result, finished, total); });
      });
  progress.reset();  // erases the line
  for (const std::string& note : report.notes) {
    std::printf("note: %s\n", note.c_str());
  }
  std::printf("\n%s", benchmark::suite_markdown(report).c_str());
  std::printf("\nwall time %.1f s (%zu jobs on %zu workers)\n", report.wall_s, report.jobs.size(),
              report.options.parallel_jobs);
  for (const auto& file : report.files) {
    std::printf("wrote %s\n", file.string().c_str());
  }
  for (const auto& file : write_sequence_reports(report)) {
    std::printf("wrote %s\n", file.string().c_str());
  }
  if (report.failed_jobs() > 0) {
    std::fprintf(stderr, "ekfslam: error: %zu of %zu runs failed (see %s)\n", report.failed_jobs(),
                 report.jobs.size(), report.files.front().string().c_str());
    return 1;
  }
  return 0;
}

}  // namespace

Subcommand add_benchmark_command(CLI::App& app) {
  auto opt = std::make_shared<BenchmarkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "benchmark",
      "Run methods over a suite of sequences; write table.md, table.csv, results.json and an "
      "HTML report per sequence");
  cmd->add_option("--suite", opt->suite,
                  "Suite: real = every dataset found under --data, every method; paper-table1 = "
                  "the paper's eight loops simulated, vro, ekf, ekf-fr, laid out as its Table I; "
                  "stress = low frame rates, low texture, fast turns simulated, and every "
                  "10th / 20th / degraded frames of the TUM folder --data (if given), every "
                  "method, with the issue's targets checked")
      ->check(CLI::IsMember(benchmark::suite_names()))
      ->capture_default_str();
  cmd->add_option("--data", opt->data,
                  "Folder searched for datasets (suite real); the TUM folder the stress suite "
                  "derives sequences from (optional)");
  const auto listed = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) {
      text += (text.empty() ? "" : ", ") + name;
    }
    return text;
  };
  cmd->add_option("--methods", opt->methods,
                  "Comma-separated methods (default: all of " +
                      listed(benchmark::default_methods("real")) +
                      "; paper-table1: " + listed(benchmark::default_methods("paper-table1")) + ")")
      ->delimiter(',');
  cmd->add_option("--runs", opt->runs,
                  "Runs (seeds 0..N-1) of each method with randomness, default 3 (real, stress) "
                  "or 10 (paper-table1); baselines run once")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--scenarios", opt->scenarios,
                  "paper-table1: comma-separated scenarios (default all eight; see simulate "
                  "--list)")
      ->delimiter(',');
  cmd->add_option("--frames", opt->frames,
                  "paper-table1, stress: only the first N frames of each sequence (quick "
                  "checks; no EPEN then)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", opt->jobs,
                  "Jobs run in parallel, each on one thread (ms/frame stay comparable)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--config", opt->config_file,
                  "YAML configuration for every method (see config --dump)")
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "--out", opt->out,
         "Output folder: the tables, runs/ with every run, report/ with an HTML report per "
         "sequence")
      ->required();
  cmd->add_flag("-q,--quiet", opt->quiet, kQuietHelp);
  return {cmd, [opt] { return run_benchmark(*opt); }};
}

}  // namespace ekfslam::app
