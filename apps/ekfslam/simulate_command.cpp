// `ekfslam simulate`: renders a simulated ToF loop (the paper's scenarios) into a ToF folder
// with ground truth, which every other command reads like recorded data.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "ekfslam/sim/tof_camera.hpp"
#include "progress_line.hpp"

namespace ekfslam::app {
namespace {

struct SimulateOptions {
  bool list = false;
  std::string scenario;
  std::string out;
  std::uint64_t seed = 0;
  std::size_t frames = 0;
  double speed = 0.0;
  double fps = 0.0;
  double noise_scale = 1.0;
  bool quiet = false;
};

int list_scenarios() {
  for (const auto* list : {&sim::scenarios(), &sim::stress_scenarios()}) {
    for (const sim::Scenario& s : *list) {
      std::printf("%-18s %s\n", s.name.c_str(), s.description.c_str());
    }
  }
  return 0;
}

int run_simulate(const SimulateOptions& opt) {
  if (opt.list) {
    return list_scenarios();
  }
  if (opt.scenario.empty() || opt.out.empty()) {
    throw ConfigError("simulate needs --scenario NAME and --out DIR (or --list)");
  }
  const sim::Scenario& scenario = sim::find_scenario(opt.scenario);
  sim::SimulationOptions options;
  options.seed = opt.seed;
  if (opt.frames > 0) {
    options.max_frames = opt.frames;
  }
  if (opt.speed > 0.0) {
    options.speed_mps = opt.speed;
  }
  if (opt.fps > 0.0) {
    options.fps = opt.fps;
  }
  options.camera = sim::with_sensor_noise_scaled(options.camera, opt.noise_scale);
  std::optional<ProgressLine> progress;  // its total is known once the loop is built
  const sim::SimulationStats stats =
      sim::simulate(scenario, opt.out, options, [&](std::size_t written, std::size_t total) {
        if (!progress) {
          progress.emplace(progress_wanted(opt.quiet), scenario.name, "frame", total);
        }
        progress->update(written);
      });
  progress.reset();  // erases the line
  std::printf("scenario:   %s (%s)\n", scenario.name.c_str(), scenario.description.c_str());
  std::printf(
      "wrote:      %s (%zu frames, loop %.2f m at %.2f m/s, %.1f frames/s, seed %llu, sensor "
      "noise x%g)\n",
      opt.out.c_str(), stats.frames, stats.path_length_m, options.speed_mps, options.fps,
      static_cast<unsigned long long>(opt.seed), opt.noise_scale);
  std::printf(
      "time:       scene %.0f ms, render %.2f ms/frame (%.0f frames/s), write %.2f "
      "ms/frame\n",
      stats.build_ms, stats.render_ms_per_frame,
      stats.render_ms_per_frame > 0.0 ? 1000.0 / stats.render_ms_per_frame : 0.0,
      stats.write_ms_per_frame);
  return 0;
}

}  // namespace

Subcommand add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Render a simulated SR4000 loop (indoor or outdoor scenario) into a ToF folder with "
      "ground truth");
  cmd->add_flag("--list", opt->list, "List the scenarios and exit");
  cmd->add_option("--scenario", opt->scenario, "Scenario name (see --list)");
  cmd->add_option("--out", opt->out, "Output folder (must not exist or be empty)");
  cmd->add_option("--seed", opt->seed, "Seed of the sensor noise (the scene is fixed by its name)");
  cmd->add_option("--frames", opt->frames, "Render only the first N frames of the loop")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--speed", opt->speed, "Robot speed [m/s] (default 0.3)")
      ->check(CLI::Range(0.01, 5.0));
  cmd->add_option("--fps", opt->fps, "Frames per second (default 10)")
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--noise-scale", opt->noise_scale,
                  "Sensor noise σ (amplitude shot and read noise, range phase noise) times the "
                  "SR4000-like default's")
      ->check(CLI::Range(0.1, 20.0))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", opt->quiet, kQuietHelp);
  return {cmd, [opt] { return run_simulate(*opt); }};
}

}  // namespace ekfslam::app
