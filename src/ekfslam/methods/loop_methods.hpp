#pragma once
// Loop closure as methods.hpp sees it: loop_methods.cpp when ekfslam is built with it
// (EKFSLAM_BUILD_LOOP, Ceres), without_loop.cpp (no method) otherwise.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/pipeline/estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"

namespace ekfslam::methods {

/// {"ekf-fr-lc"} with loop closure; empty without it.
[[nodiscard]] std::vector<std::string> loop_method_names();

/// The estimator of `method`; nullptr when it is not a loop-closure method.
[[nodiscard]] std::unique_ptr<pipeline::Estimator> make_loop_estimator(
    const std::string& method, const pipeline::MethodConfig& config, const core::Pose& T_world_cam0,
    std::uint64_t seed);

/// Before the run: the run files a method writes as it goes (ekf-fr-lc: loops.jsonl) are
/// opened in `dir`; nothing for the other methods.
void start_method_outputs(pipeline::Estimator& estimator, const std::filesystem::path& dir);

/// The run files a method writes besides the common ones (ekf-fr-lc:
/// trajectory_optimized.txt, loops.jsonl, graph.g2o) into `dir`, after the run; returns
/// what summary.json gets under "loop", or null for the other methods.
nlohmann::json write_method_outputs(const pipeline::Estimator& estimator,
                                    const std::filesystem::path& dir);

/// The size of a method's pose graph so far (ekf-fr-lc).
struct GraphSize {
  std::size_t keyframes = 0;
  std::size_t nodes = 0;
  std::size_t edges = 0;
};
/// std::nullopt for the methods without one.
[[nodiscard]] std::optional<GraphSize> graph_size(const pipeline::Estimator& estimator);

/// After the run, the trajectory the method optimized (ekf-fr-lc: one pose per processed
/// step, trajectory_optimized.txt); std::nullopt for the other methods.
[[nodiscard]] std::optional<io::Trajectory> optimized_trajectory(
    const pipeline::Estimator& estimator);

}  // namespace ekfslam::methods
