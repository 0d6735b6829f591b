// ekfslam built without the baselines (EKFSLAM_BUILD_BASELINES=OFF): there are none.

#include "ekfslam/methods/baseline_methods.hpp"

namespace ekfslam::methods {

std::vector<std::string> baseline_method_names() {
  return {};
}

std::unique_ptr<pipeline::Estimator> make_baseline_estimator(const std::string&,
                                                             const pipeline::MethodConfig&,
                                                             const core::Pose&) {
  return nullptr;
}

}  // namespace ekfslam::methods
