// `ekfslam run DATASET --method M --out DIR`: runs an estimator over a dataset and writes
// trajectory.txt, log.jsonl and summary.json.

#include <unistd.h>

#include <opencv2/core/utility.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/pipeline/run_writer.hpp"

namespace ekfslam::app {
namespace {

struct RunOptions {
  std::string dataset;
  std::string method = "vro";
  std::string config_file;
  std::uint64_t seed = 0;
  std::string frames;
  std::string out;
  int threads = 1;
};

// Writes the run's files and, when stderr is a terminal, draws a progress bar.
class RunProgress : public pipeline::RunObserver {
 public:
  RunProgress(pipeline::RunWriter& writer, std::size_t first, std::size_t total)
      : writer_(writer), first_(first), total_(total), draw_(::isatty(STDERR_FILENO) == 1) {}

  void on_step(std::size_t index, const pipeline::StepResult& step) override {
    writer_.on_step(index, step);
    draw(index);
  }
  void on_frame_error(std::size_t index, double timestamp, const std::string& message) override {
    writer_.on_frame_error(index, timestamp, message);
    draw(index);
  }
  void done() const {
    if (draw_) {
      std::fputs("\n", stderr);
    }
  }

 private:
  void draw(std::size_t index) const {
    if (!draw_) {
      return;
    }
    constexpr int kWidth = 40;
    const std::size_t done = index - first_ + 1;
    const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total_, 1));
    std::fprintf(stderr, "\r[%-*s] %zu/%zu", kWidth, std::string(filled, '#').c_str(), done,
                 total_);
    std::fflush(stderr);
  }

  pipeline::RunWriter& writer_;
  std::size_t first_;
  std::size_t total_;
  bool draw_;
};

int run_run(const RunOptions& opt) {
  cv::setNumThreads(opt.threads);
  const config::Config cfg =
      opt.config_file.empty() ? config::Config{} : config::load_config(opt.config_file);
  pipeline::FrameRange range;
  if (!opt.frames.empty()) {
    range = pipeline::parse_frame_range(opt.frames);
  }
  const auto dataset = io::open_dataset(opt.dataset, cfg.dataset);
  range = pipeline::clamp_frame_range(range, dataset->size());  // before --out is created
  const core::Pose T0 = pipeline::initial_pose(*dataset, range.begin, cfg.method.pipeline);
  const auto estimator = pipeline::make_estimator(opt.method, cfg.method, T0, opt.seed);

  pipeline::RunWriter writer(opt.out);
  RunProgress progress(writer, range.begin, range.end - range.begin);
  const pipeline::RunSummary summary =
      pipeline::run_sequence(*dataset, *estimator, range, progress);
  progress.done();

  nlohmann::json extra = pipeline::dataset_provenance(*dataset);
  extra["seed"] = opt.seed;
  extra["first_frame"] = range.begin;
  extra["threads"] = opt.threads;
  extra["config"] = config::config_to_json(cfg);
  writer.finish(summary, extra);

  std::printf(
      "%s: %zu frames (%zu processed, %zu unreadable), %zu VRO failures, %.2f ms/frame "
      "(%.1f frames/s)\n",
      summary.method.c_str(), summary.frames, summary.steps, summary.frame_errors,
      summary.vro_failures, summary.ms_per_frame, summary.fps);
  if (summary.filter_steps > 0) {
    std::printf("%zu resets, mean map size %.1f features\n", summary.resets, summary.mean_map_size);
  }
  std::printf("wrote %s/{trajectory.txt, log.jsonl, summary.json}\n", opt.out.c_str());
  return 0;
}

}  // namespace

Subcommand add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run an estimator over a dataset; write trajectory.txt, log.jsonl, summary.json");
  cmd->add_option("dataset", opt->dataset, "Dataset folder (TUM RGB-D, ToF folder or SR4000)")
      ->required();
  cmd->add_option("--method", opt->method, "Estimator")
      ->check(CLI::IsMember(pipeline::method_names()))
      ->capture_default_str();
  cmd->add_option("--config", opt->config_file, "YAML configuration file (see config --dump)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", opt->seed, "Seed of every random draw (RANSAC, bootstrap, sampling)")
      ->capture_default_str();
  cmd->add_option("--frames", opt->frames, "Frame range A:B (B exclusive; A: or :B)");
  cmd->add_option("--out", opt->out, "Output folder (created if missing)")->required();
  cmd->add_option("--threads", opt->threads,
                  "Threads OpenCV may use (1 = one core, as the timing targets; 0 = all)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  return {cmd, [opt] { return run_run(*opt); }};
}

}  // namespace ekfslam::app
