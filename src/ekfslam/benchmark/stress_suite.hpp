#pragma once
// Suite `stress`: the hard data the filter must survive ("never worse than its own
// odometry"), made from what we have, each sequence with ground truth (docs/stress.md):
//
//   simulated (rendered into OUT/data/):
//     stress-indoor7-fps3, -fps1.5    paper-indoor-7 at 3 and 1.5 frames/s (0.1, 0.2 m a frame)
//     stress-outdoor2-fps3, -fps1.5   paper-outdoor-2 likewise
//     stress-lowtexture               paper-indoor-7's room, the far 40 % at half the contrast
//     stress-notexture                the same without texture there
//     stress-fastturn                 a loop with tight corners, driven at 0.5 m/s
//   derived from a recorded TUM folder given as --data (written into OUT/data/):
//     <folder>-every10, -every20      every 10th / 20th frame
//     <folder>-degraded               every 5th frame, contrast × 0.4, Gaussian blur σ 1.5 px
//
// Every method runs on every sequence; table.md starts with the suite's own section: per
// sequence the ATE, jumps, resets and failures of the methods, and the targets
// checked as PASS / FAIL lines.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/benchmark/sequences.hpp"
#include "ekfslam/benchmark/suite.hpp"
#include "ekfslam/io/tum_subsequence.hpp"

namespace ekfslam::benchmark {

/// A simulated stress sequence: a scenario driven at its own speed and frame rate.
struct SimulatedStress {
  std::string name;
  std::string scenario;  ///< sim::find_scenario()
  double fps = 10.0;
  double speed_mps = 0.3;
  /// The sensor noise's σ times the default's (sim::with_sensor_noise_scaled).
  double sensor_noise_scale = 1.0;
  std::string stresses;  ///< what it stresses and how it is made (table.md)
};

/// A stress sequence derived from a recorded TUM folder, named "<folder>-<suffix>".
struct DerivedStress {
  std::string suffix;
  io::TumSubsequenceOptions options;
  std::string stresses;
};

const std::vector<SimulatedStress>& stress_simulated_sequences();
const std::vector<DerivedStress>& stress_derived_sequences();

/// The sequences the suite runs, in its order: the simulated ones, then those derived from
/// `data_dir` when it is given ("<its folder name>-<suffix>"). Plans only: renders nothing.
std::vector<std::string> stress_sequence_names(const std::filesystem::path& data_dir);

/// What a stress sequence named `name` stresses (empty for a name not of the suite).
std::string stress_description(const std::string& name);

/// Renders the simulated sequences and writes the derived ones (when data_dir is given; it
/// must then be a TUM folder) into out_data_dir, and describes them. `notes` gets a line
/// when data_dir is empty (the derived sequences are skipped). Throws InputError when
/// data_dir is not a TUM folder.
[[nodiscard]] std::vector<Sequence> prepare_stress_sequences(
    const std::filesystem::path& data_dir, const std::filesystem::path& out_data_dir,
    const SimulatedSequences& simulation, std::size_t parallel_jobs,
    std::vector<std::string>& notes);

}  // namespace ekfslam::benchmark
