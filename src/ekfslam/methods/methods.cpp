#include "ekfslam/methods/methods.hpp"

#include <algorithm>

#include "ekfslam/methods/baseline_methods.hpp"
#include "ekfslam/methods/loop_methods.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"

namespace ekfslam::methods {
namespace {

bool listed(const std::vector<std::string>& names, const std::string& method) {
  return std::find(names.begin(), names.end(), method) != names.end();
}

}  // namespace

std::vector<std::string> method_names() {
  std::vector<std::string> names = pipeline::method_names();
  for (const std::string& loop : loop_method_names()) {
    names.push_back(loop);
  }
  for (const std::string& baseline : baseline_method_names()) {
    names.push_back(baseline);
  }
  return names;
}

bool method_uses_seed(const std::string& method) {
  if (listed(pipeline::method_names(), method) || listed(loop_method_names(), method)) {
    return true;
  }
  if (listed(baseline_method_names(), method)) {
    return false;
  }
  throw pipeline::unknown_method(method, method_names());
}

std::unique_ptr<pipeline::Estimator> make_estimator(const std::string& method,
                                                    const pipeline::MethodConfig& config,
                                                    const core::Pose& T_world_cam0,
                                                    std::uint64_t seed) {
  if (listed(pipeline::method_names(), method)) {
    return pipeline::make_estimator(method, config, T_world_cam0, seed);
  }
  if (auto estimator = make_loop_estimator(method, config, T_world_cam0, seed)) {
    return estimator;
  }
  if (auto estimator = make_baseline_estimator(method, config, T_world_cam0)) {
    return estimator;
  }
  throw pipeline::unknown_method(method, method_names());
}

}  // namespace ekfslam::methods
