#pragma once
// Simulated sequences of a benchmark: scenarios rendered (sim/simulation.hpp) into folders
// of the suite's data folder, then described like recorded ones.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "ekfslam/benchmark/sequences.hpp"
#include "ekfslam/sim/simulation.hpp"

namespace ekfslam::benchmark {

/// One sequence to render: `scenario` with `options` into data_dir/<name>.
struct Rendering {
  std::string name;
  const sim::Scenario* scenario = nullptr;
  sim::SimulationOptions options;
};

/// Renders each into data_dir/<name>, replacing what is there, on `parallel_jobs` threads
/// (each builds its own scene), and describes each as a sequence, in the order given.
[[nodiscard]] std::vector<Sequence> render_sequences(const std::filesystem::path& data_dir,
                                                     const std::vector<Rendering>& renderings,
                                                     std::size_t parallel_jobs);

}  // namespace ekfslam::benchmark
