#pragma once
// Suite `paper-table1`: the paper's eight loops (Table I), simulated with ground truth, each
// run by vro, ekf and ekf-fr over seeds 0 … runs−1, and the table laid out as the paper's:
// EPEN mean (std) per method, EPENR of ekf and ekf-fr relative to vro, the averages, and
// the paper's own figures beside ours (docs/simulator.md).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/benchmark/sequences.hpp"
#include "ekfslam/benchmark/suite.hpp"

namespace ekfslam::benchmark {

/// The methods of Table I, in its column order.
std::vector<std::string> paper_table1_methods();

/// Renders each scenario of `simulation` (all eight when it names none) into
/// data_dir/<name>, replacing what is there, on `parallel_jobs` threads, and describes each
/// as a sequence, in Table I order. Throws ConfigError for an unknown scenario.
std::vector<Sequence> simulate_paper_sequences(const std::filesystem::path& data_dir,
                                               const SimulatedSequences& simulation,
                                               std::size_t parallel_jobs);

/// The Table I section of table.md: one row per loop (EPEN mean (std) of each method,
/// EPENR, ATE and RPE), the averages, the paper's averages, and the targets
/// checked (ekf-fr below ekf on every loop; ekf-fr's average EPEN ≤ 33 % of vro's).
std::string paper_table1_markdown(const SuiteReport& report);

}  // namespace ekfslam::benchmark
