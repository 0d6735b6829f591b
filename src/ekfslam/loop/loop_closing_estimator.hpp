#pragma once
// `ekf-fr-lc`: ekf-fr with loop closure over its submaps (docs/loop_closure.md). The filter
// runs unchanged; every process that ends at a reset becomes a submap of the pose graph
// (loop_closure.hpp), and the reported pose is the filter's corrected through its anchor:
// T_world_cam = correction ∘ T_world_cam_filter, correction = the running process's
// optimized anchor ∘ its online anchor⁻¹ (identity until a loop is accepted).
// optimized_trajectory() re-expresses every step in its process's optimized anchor.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/loop/loop_closure.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"

namespace ekfslam::loop {

class LoopClosingEstimator : public pipeline::Estimator {
 public:
  LoopClosingEstimator(const frontend::VroConfig& vro, const pipeline::EkfSlamConfig& ekf,
                       const LoopClosureConfig& loop, const core::Pose& T_world_cam0,
                       std::uint64_t seed);

  std::string name() const override { return "ekf-fr-lc"; }
  pipeline::StepResult process(const io::Frame& frame) override;
  /// The filter's map, corrected like the pose.
  std::vector<pipeline::MapFeature> map() const override;

  /// The same step on features extracted elsewhere (EkfSlamEstimator::process_features).
  pipeline::StepResult process_features(double timestamp, frontend::FrameFeatures features,
                                        const camera::PinholeCamera& camera);

  /// Every step so far, each in its process's anchor as the graph has it now.
  io::Trajectory optimized_trajectory() const;
  /// Every loop candidate examined so far (loops.jsonl).
  const std::vector<LoopCandidate>& candidates() const { return candidates_; }
  const LoopClosure& loop_closure() const { return loop_; }
  /// Milliseconds spent in loop detection and optimization (not in the filter's step).
  double loop_ms() const { return loop_ms_; }

 private:
  pipeline::StepResult after_filter_step(pipeline::StepResult step);

  pipeline::EkfSlamEstimator filter_;
  LoopClosure loop_;
  std::optional<pipeline::FilterProcess> ended_;  ///< set by the filter's hook in a step
  std::vector<WorldKeyframe> keyframes_;          ///< of the running process (online poses)
  struct StepRecord {
    std::size_t node = 0;  ///< its process's node in the graph
    double timestamp = 0.0;
    core::Pose T_anchor_cam;
  };
  std::vector<StepRecord> steps_;
  std::vector<LoopCandidate> candidates_;
  double loop_ms_ = 0.0;
};

/// The pose covariance (7×7 over [r, q]) of T' = T_c ∘ T for a constant correction T_c.
Mat7 corrected_pose_covariance(const core::Pose& T_c, const Mat7& P);

}  // namespace ekfslam::loop
