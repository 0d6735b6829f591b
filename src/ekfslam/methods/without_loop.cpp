// ekfslam built without loop closure (EKFSLAM_BUILD_LOOP=OFF): no such method.

#include "ekfslam/methods/loop_methods.hpp"

namespace ekfslam::methods {

std::vector<std::string> loop_method_names() {
  return {};
}

std::unique_ptr<pipeline::Estimator> make_loop_estimator(const std::string&,
                                                         const pipeline::MethodConfig&,
                                                         const core::Pose&, std::uint64_t) {
  return nullptr;
}

void start_method_outputs(pipeline::Estimator&, const std::filesystem::path&) {}

nlohmann::json write_method_outputs(const pipeline::Estimator&, const std::filesystem::path&) {
  return nullptr;
}

std::optional<GraphSize> graph_size(const pipeline::Estimator&) {
  return std::nullopt;
}

std::optional<io::Trajectory> optimized_trajectory(const pipeline::Estimator&) {
  return std::nullopt;
}

}  // namespace ekfslam::methods
