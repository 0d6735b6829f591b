// A long simulated run: a scenario's loop driven lap after lap (sim::LoopRenderer), every
// frame rendered in memory and processed by an estimator (`ekf-fr` by default, built by
// methods::make_estimator as `ekfslam run` builds it, one OpenCV thread). For every block
// of frames it prints the estimator's CPU ms per frame, the process's resident set and its
// peak so far, and the features in the filter; none of them may grow with the length of
// the run (docs/robustness.md, "Long runs"). With ekf-fr-lc also its loop closure's wall ms
// per frame, detection (keyframes, candidates, verification) and the pose graph's solves
// apart, the block's worst step of solves, and the pose graph's keyframes, nodes and edges
// at the block's end (docs/loop_closure.md). For every method the RMS error of the reported
// positions over the block against the truth (`pos_rmse` [m]; the run starts at the true pose).
//
//   build/bench/long_run [--frames 20000] [--block 1000] [--scenario paper-indoor-7]
//                        [--method ekf-fr] [--config FILE] [--seed 0] [--out DIR]
// (ekf-fr-lc streams loops.jsonl into DIR as it runs, as `ekfslam run` does).

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "ekfslam/config/config.hpp"
#include "ekfslam/core/process_memory.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/methods/loop_methods.hpp"
#include "ekfslam/methods/methods.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/sim/loop_renderer.hpp"

namespace {

using namespace ekfslam;

struct Options {
  std::size_t frames = 20000;
  std::size_t block = 1000;
  std::string scenario = "paper-indoor-7";
  std::string method = "ekf-fr";
  std::string config_file;
  std::string out;  ///< where a method writes the run files it writes as it goes
  std::uint64_t seed = 0;
};

/// What the frames of one block cost and left in the filter.
struct Block {
  double estimator_cpu_ms = 0.0;
  double render_ms = 0.0;
  std::size_t frames = 0;
  std::size_t map_size_sum = 0;
  std::size_t map_size_max = 0;
  std::size_t resets = 0;
  double loop_detection_ms = 0.0;  ///< ekf-fr-lc's stages (wall ms), 0 for the others
  double loop_optimization_ms = 0.0;
  double loop_optimization_max_ms = 0.0;  ///< the block's worst step
  double squared_error_sum = 0.0;         ///< of the reported positions against the truth

  void add(const pipeline::StepResult& step, double cpu_ms, double frame_render_ms,
           const core::Pose& T_world_cam_true) {
    squared_error_sum += (step.T_world_cam.t - T_world_cam_true.t).squaredNorm();
    for (const auto& [stage, ms] : step.ms_per_stage) {
      if (stage == "loop_detection") {
        loop_detection_ms += ms;
      } else if (stage == "loop_optimization") {
        loop_optimization_ms += ms;
        loop_optimization_max_ms = std::max(loop_optimization_max_ms, ms);
      }
    }
    estimator_cpu_ms += cpu_ms;
    render_ms += frame_render_ms;
    ++frames;
    if (step.filter) {
      map_size_sum += step.filter->map_size;
      map_size_max = std::max(map_size_max, step.filter->map_size);
      resets += step.filter->reset ? 1 : 0;
    }
  }
};

void print_header() {
  std::printf("%8s %6s %14s %10s %8s %9s %9s %8s %7s %8s %8s %8s %8s %9s %7s %7s\n", "frames",
              "laps", "cpu_ms/frame", "render_ms", "rss_MiB", "peak_MiB", "map_mean", "map_max",
              "resets", "loop_ms", "opt_ms", "opt_max", "pos_rmse", "keyframes", "nodes", "edges");
}

void print_block(std::size_t frames_done, double laps, const Block& block,
                 const std::optional<methods::GraphSize>& graph) {
  const core::ProcessMemory memory = core::process_memory();
  const double n = static_cast<double>(std::max<std::size_t>(block.frames, 1));
  std::printf("%8zu %6.1f %14.2f %10.2f %8.1f %9.1f %9.1f %8zu %7zu %8.2f %8.2f %8.1f %8.3f",
              frames_done, laps, block.estimator_cpu_ms / n, block.render_ms / n,
              static_cast<double>(memory.rss_kib) / 1024.0,
              static_cast<double>(memory.peak_rss_kib) / 1024.0,
              static_cast<double>(block.map_size_sum) / n, block.map_size_max, block.resets,
              block.loop_detection_ms / n, block.loop_optimization_ms / n,
              block.loop_optimization_max_ms, std::sqrt(block.squared_error_sum / n));
  if (graph) {
    std::printf(" %9zu %7zu %7zu\n", graph->keyframes, graph->nodes, graph->edges);
  } else {
    std::printf(" %9s %7s %7s\n", "-", "-", "-");
  }
  std::fflush(stdout);
}

int run(const Options& opt) {
  cv::setNumThreads(1);
  sim::SimulationOptions simulation;
  simulation.seed = opt.seed;
  const sim::LoopRenderer renderer(sim::find_scenario(opt.scenario), simulation);
  const config::Config cfg =
      opt.config_file.empty() ? config::Config{} : config::load_config(opt.config_file);
  const auto estimator =
      methods::make_estimator(opt.method, cfg.method, renderer.pose(0).T_world_cam, opt.seed);
  // As `ekfslam run` does: ekf-fr-lc streams its loop candidates to loops.jsonl.
  const std::filesystem::path out =
      opt.out.empty() ? std::filesystem::temp_directory_path() / "ekfslam_long_run"
                      : std::filesystem::path(opt.out);
  std::filesystem::create_directories(out);
  methods::start_method_outputs(*estimator, out);
  const double frames_per_lap = static_cast<double>(renderer.loop().size() - 1);
  std::printf("%s (%s) on %s: %zu frames, %.0f a lap, blocks of %zu\n", opt.method.c_str(),
              opt.config_file.empty() ? "default config" : opt.config_file.c_str(),
              opt.scenario.c_str(), opt.frames, frames_per_lap, opt.block);
  print_header();
  Block block;
  for (std::size_t k = 0; k < opt.frames; ++k) {
    const core::TimePoint render_start = core::now();
    const io::Frame frame = renderer.render(k);
    const double render_ms = core::ms_since(render_start);
    const double cpu_start = core::thread_cpu_ms();
    const pipeline::StepResult step = estimator->process(frame);
    block.add(step, core::thread_cpu_ms() - cpu_start, render_ms, renderer.pose(k).T_world_cam);
    if (block.frames == opt.block || k + 1 == opt.frames) {
      print_block(k + 1, static_cast<double>(k + 1) / frames_per_lap, block,
                  methods::graph_size(*estimator));
      block = Block{};
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  core::retain_freed_memory();  // as the ekfslam app does
  Options opt;
  CLI::App app{"A long simulated run, lap after lap: CPU time, memory and map size per block"};
  app.add_option("--frames", opt.frames, "Frames to render and process")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--block", opt.block, "Frames per printed block")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--scenario", opt.scenario, "Scenario (ekfslam simulate --list)")
      ->capture_default_str();
  app.add_option("--method", opt.method, "Estimator")
      ->check(CLI::IsMember(methods::method_names()))
      ->capture_default_str();
  app.add_option("--out", opt.out,
                 "Folder for the files a method writes as it runs (ekf-fr-lc: loops.jsonl); "
                 "default: ekfslam_long_run in the temporary folder");
  app.add_option("--config", opt.config_file, "YAML configuration file (ekfslam config --dump)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", opt.seed, "Seed of the sensor noise and the estimator")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "long_run: error: %s\n", e.what());
    return 1;
  }
}
