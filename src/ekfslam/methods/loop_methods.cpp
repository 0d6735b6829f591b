// ekfslam built with loop closure (EKFSLAM_BUILD_LOOP): ekf-fr-lc.

#include "ekfslam/methods/loop_methods.hpp"

#include "ekfslam/loop/loop_closing_estimator.hpp"
#include "ekfslam/loop/loop_outputs.hpp"

namespace ekfslam::methods {

std::vector<std::string> loop_method_names() {
  return {"ekf-fr-lc"};
}

std::unique_ptr<pipeline::Estimator> make_loop_estimator(const std::string& method,
                                                         const pipeline::MethodConfig& config,
                                                         const core::Pose& T_world_cam0,
                                                         std::uint64_t seed) {
  if (method != "ekf-fr-lc") {
    return nullptr;
  }
  return std::make_unique<loop::LoopClosingEstimator>(config.vro, config.ekf, config.loop,
                                                      T_world_cam0, seed);
}

void start_method_outputs(pipeline::Estimator& estimator, const std::filesystem::path& dir) {
  if (auto* lc = dynamic_cast<loop::LoopClosingEstimator*>(&estimator)) {
    loop::stream_loop_candidates(dir, *lc);
  }
}

nlohmann::json write_method_outputs(const pipeline::Estimator& estimator,
                                    const std::filesystem::path& dir) {
  if (const auto* lc = dynamic_cast<const loop::LoopClosingEstimator*>(&estimator)) {
    return loop::write_loop_outputs(dir, *lc);
  }
  return nullptr;
}

std::optional<GraphSize> graph_size(const pipeline::Estimator& estimator) {
  if (const auto* lc = dynamic_cast<const loop::LoopClosingEstimator*>(&estimator)) {
    const loop::LoopClosure& loop = lc->loop_closure();
    return GraphSize{loop.keyframe_count(), loop.graph().node_count(), loop.graph().edges().size()};
  }
  return std::nullopt;
}

std::optional<io::Trajectory> optimized_trajectory(const pipeline::Estimator& estimator) {
  if (const auto* lc = dynamic_cast<const loop::LoopClosingEstimator*>(&estimator)) {
    return lc->optimized_trajectory();
  }
  return std::nullopt;
}

}  // namespace ekfslam::methods
