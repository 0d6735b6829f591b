#include "ekfslam/methods/baseline_methods.hpp"

#include "ekfslam/methods/baseline_estimator.hpp"

namespace ekfslam::methods {

std::vector<std::string> baseline_method_names() {
  return baseline::baseline_method_names();
}

std::unique_ptr<pipeline::Estimator> make_baseline_estimator(const std::string& method,
                                                             const pipeline::MethodConfig& config,
                                                             const core::Pose& T_world_cam0) {
  const auto kind = baseline::parse_baseline_method(method);
  if (!kind) {
    return nullptr;
  }
  const frontend::FeatureConfig& features = config.vro.features;
  return std::make_unique<BaselineEstimator>(
      *kind, config.baseline,
      baseline::BaselineInput{features.intensity, features.min_confidence_ratio}, T_world_cam0);
}

}  // namespace ekfslam::methods
