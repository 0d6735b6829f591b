#pragma once
// Renders a scenario's loop into a ToF folder (docs/formats.md) with its ground truth, as
// `ekfslam simulate` does: the dataset then opens like a recorded one.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>

#include "ekfslam/sim/loop_trajectory.hpp"
#include "ekfslam/sim/scenarios.hpp"
#include "ekfslam/sim/tof_camera.hpp"

namespace ekfslam::sim {

struct SimulationOptions {
  TofCameraConfig camera;
  RobotMount mount;
  double speed_mps = 0.3;  ///< the P3-AT's cruising speed on rough ground
  double fps = 10.0;       ///< frames per second (the SR4000 gives up to 54)
  std::uint64_t seed = 0;  ///< draws the sensor noise of every frame
  /// Render only the first N frames (tests); the ground truth covers the same frames.
  std::optional<std::size_t> max_frames;
};

struct SimulationStats {
  std::size_t frames = 0;
  double path_length_m = 0.0;
  double build_ms = 0.0;             ///< scene construction (meshes, acceleration structure)
  double render_ms_per_frame = 0.0;  ///< ray casting + sensor model, mean
  double write_ms_per_frame = 0.0;   ///< PNG encoding and writing, mean
};

/// Told after each frame written: frames written, frames in all (it may throw: the
/// simulation stops there).
using SimulationProgress = std::function<void(std::size_t written, std::size_t total)>;

/// Writes `scenario` rendered with `options` into `out_dir` (which must not exist or be
/// empty). Throws InputError when it cannot be written, ConfigError for bad options.
SimulationStats simulate(const Scenario& scenario, const std::filesystem::path& out_dir,
                         const SimulationOptions& options, const SimulationProgress& progress = {});

/// The random source of frame `index` of a rendering with `seed`: frames are independent
/// of each other and of the order they are rendered in.
core::RandomSource frame_noise_source(std::uint64_t seed, std::size_t index);

}  // namespace ekfslam::sim
