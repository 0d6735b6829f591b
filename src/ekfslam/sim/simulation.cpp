#include "ekfslam/sim/simulation.hpp"

#include <algorithm>

#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/io/tof_folder_writer.hpp"
#include "ekfslam/sim/loop_renderer.hpp"

namespace ekfslam::sim {

core::RandomSource frame_noise_source(std::uint64_t seed, std::size_t index) {
  return core::RandomSource(
      core::splitmix64(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(index) + 1));
}

SimulationStats simulate(const Scenario& scenario, const std::filesystem::path& out_dir,
                         const SimulationOptions& options, const SimulationProgress& progress) {
  const LoopRenderer renderer(scenario, options);
  SimulationStats stats;
  stats.build_ms = renderer.build_ms();
  stats.path_length_m = renderer.world().path.length();
  io::Trajectory truth = renderer.loop();
  if (options.max_frames && *options.max_frames < truth.size()) {
    truth.resize(*options.max_frames);
  }

  io::TofFolderWriter writer(out_dir, options.camera.intrinsics, camera::RangeType::radial);
  double render_ms = 0.0, write_ms = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto render_start = core::now();
    const io::Frame frame = renderer.render(k);
    render_ms += core::ms_since(render_start);
    const auto write_start = core::now();
    writer.add(frame);
    write_ms += core::ms_since(write_start);
    if (progress) {
      progress(k + 1, truth.size());
    }
  }
  writer.write_ground_truth(truth);
  stats.frames = truth.size();
  const double n = static_cast<double>(std::max<std::size_t>(stats.frames, 1));
  stats.render_ms_per_frame = render_ms / n;
  stats.write_ms_per_frame = write_ms / n;
  return stats;
}

}  // namespace ekfslam::sim
