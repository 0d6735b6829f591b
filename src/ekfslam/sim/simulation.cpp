#include "ekfslam/sim/simulation.hpp"

#include <algorithm>

#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"

namespace ekfslam::sim {

core::RandomSource frame_noise_source(std::uint64_t seed, std::size_t index) {
  return core::RandomSource(
      core::splitmix64(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(index) + 1));
}

SimulationStats simulate(const Scenario& scenario, const std::filesystem::path& out_dir,
                         const SimulationOptions& options) {
  const TofCamera camera(options.camera);
  SimulationStats stats;
  const auto build_start = core::now();
  const World world = build_world(scenario);
  stats.build_ms = core::ms_since(build_start);
  io::Trajectory truth =
      loop_trajectory(world.path, world.terrain, options.mount, options.speed_mps, options.fps);
  if (options.max_frames && *options.max_frames < truth.size()) {
    truth.resize(*options.max_frames);
  }
  stats.path_length_m = world.path.length();

  io::TofFolderWriter writer(out_dir, options.camera.intrinsics, camera::RangeType::radial);
  double render_ms = 0.0, write_ms = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    core::RandomSource rng = frame_noise_source(options.seed, k);
    const auto render_start = core::now();
    const io::Frame frame =
        camera.render(world.scene, truth[k].T_world_cam, truth[k].timestamp, rng);
    render_ms += core::ms_since(render_start);
    const auto write_start = core::now();
    writer.add(frame);
    write_ms += core::ms_since(write_start);
  }
  writer.write_ground_truth(truth);
  stats.frames = truth.size();
  const double n = static_cast<double>(std::max<std::size_t>(stats.frames, 1));
  stats.render_ms_per_frame = render_ms / n;
  stats.write_ms_per_frame = write_ms / n;
  return stats;
}

}  // namespace ekfslam::sim
