// `ekfslam consistency --out DIR [--runs N] [--steps K] [--seed S] [--jobs J] [--noise-scale F]
// [--config FILE]`:
// the Monte-Carlo consistency study on the feature-level simulation (average pose NEES per
// step against its 95 % χ² bounds for ekf, ekf-fr with paper bounds and ekf-fr with exact
// bounds; src/ekfslam/benchmark/consistency_study.hpp).

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ekfslam/benchmark/consistency_study.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/io/output_folder.hpp"
#include "progress_line.hpp"

namespace ekfslam::app {
namespace {

struct ConsistencyOptions {
  std::string out;
  std::size_t runs = 50;
  std::size_t steps = 300;
  std::uint64_t seed = 0;
  std::size_t jobs = 2;
  double noise_scale = 1.0;
  std::string config_file;
  bool quiet = false;
};

int run_consistency(const ConsistencyOptions& opt) {
  io::create_output_folder(opt.out);  // before the study, which takes a while
  benchmark::ConsistencyStudyOptions options;
  options.runs = opt.runs;
  options.steps = opt.steps;
  options.seed = opt.seed;
  options.workers = opt.jobs;
  options.noise_scale = opt.noise_scale;
  if (!opt.config_file.empty()) {
    options.method = config::load_config(opt.config_file).method;
  }
  ProgressLine progress(progress_wanted(opt.quiet), "consistency", "run", opt.runs);
  progress.update(0);
  const benchmark::ConsistencyStudy study = benchmark::run_consistency_study(
      options, [&](std::size_t finished, std::size_t) { progress.update(finished); });
  progress.clear();
  const auto files = benchmark::write_consistency_study(study, opt.out);
  std::printf("%s", benchmark::consistency_table(study).c_str());
  std::printf("\nwall time %.1f s (%zu runs on %zu workers)\n", study.wall_s, opt.runs, opt.jobs);
  for (const auto& file : files) {
    std::printf("wrote %s\n", file.string().c_str());
  }
  return 0;
}

}  // namespace

Subcommand add_consistency_command(CLI::App& app) {
  auto opt = std::make_shared<ConsistencyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "consistency",
      "Monte-Carlo consistency study on the feature-level simulation: average pose NEES per "
      "step with its 95 % chi-square bounds for ekf and ekf-fr (paper and exact bounds); write "
      "nees.csv, summary.csv, summary.json and nees.svg");
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_option("--runs", opt->runs, "Monte-Carlo runs (run r uses seed S + r)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--steps", opt->steps, "Steps per run after the first frame (3 cm each)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Base seed of the runs")->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Runs in parallel (the results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--noise-scale", opt->noise_scale,
                  "Draw the keypoints' pixel and range noise with this many times the sigma the "
                  "filter is told (1: the filter's own model; > 1: a mismatch the consistency "
                  "test should catch)")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--config", opt->config_file,
                  "YAML configuration of the estimators (see config --dump); the "
                  "consistency bounds are set per variant")
      ->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", opt->quiet, kQuietHelp);
  return {cmd, [opt] { return run_consistency(*opt); }};
}

}  // namespace ekfslam::app
