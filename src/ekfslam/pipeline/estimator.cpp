#include "ekfslam/pipeline/estimator.hpp"

#include "ekfslam/pipeline/step_from_vro.hpp"

namespace ekfslam::pipeline {

const char* to_string(UpdateOutcome outcome) {
  switch (outcome) {
    case UpdateOutcome::none:
      return "none";
    case UpdateOutcome::updated:
      return "updated";
    case UpdateOutcome::too_few_icms:
      return "too_few_icms";
    case UpdateOutcome::no_consensus:
      return "no_consensus";
    case UpdateOutcome::update_failed:
      return "update_failed";
    case UpdateOutcome::prediction_failed:
      return "prediction_failed";
  }
  return "unknown";
}

double StepResult::total_ms() const {
  double total = 0.0;
  for (const auto& [stage, ms] : ms_per_stage) {
    total += ms;
  }
  return total;
}

bool StepResult::repeated_frame() const {
  return vro_status == frontend::to_string(frontend::VroStatus::frozen_frame);
}

StepResult step_from_vro(double timestamp, const frontend::VroResult& vro,
                         const frontend::FrameFeatures& current, bool record_features) {
  StepResult step;
  step.timestamp = timestamp;
  step.vro_failed = vro.failed();
  step.vro_status = frontend::to_string(vro.status);
  step.vro_retried = vro.retried;
  step.vro_guided = vro.guided != frontend::GuidedPrior::none;
  step.vro_guided_prior = frontend::to_string(vro.guided);
  step.keypoints = vro.keypoints;
  step.detection_passes = current.detection_passes;
  step.range_compensated = current.range_compensated;
  step.amplitude_falloff = current.amplitude_falloff;
  step.matches = vro.matches;
  step.inliers = vro.inliers;
  step.ms_per_stage = {{"features", vro.timing.features_ms},
                       {"matching", vro.timing.matching_ms},
                       {"ransac", vro.timing.ransac_ms},
                       {"covariance", vro.timing.covariance_ms}};
  if (record_features) {
    step.vro_inlier_pixels.reserve(vro.inlier_matches.size());
    for (const frontend::Match& m : vro.inlier_matches) {
      step.vro_inlier_pixels.push_back(current.keypoints[m.current].pixel);
    }
  }
  return step;
}

}  // namespace ekfslam::pipeline
