#pragma once
// `ekf-fr-lc`: ekf-fr with loop closure over keyframes (docs/loop_closure.md). The filter
// runs unchanged; every KeyframeConfig::translation_m / rotation_rad of online motion the
// step's keypoints become a keyframe, a pose of the pose graph (loop_closure.hpp) linked to
// the previous one by the filter process's covariance of the increment (process_link.hpp;
// across a reset compounded with the reset's link). The reported pose is the filter's
// corrected through the latest keyframe: T_world_cam = correction ∘ T_world_cam_filter,
// correction = that keyframe's optimized pose ∘ its online pose⁻¹ (identity until a loop is
// accepted). optimized_trajectory() re-expresses every step in its latest keyframe's node.

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/frontend/features.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/loop/loop_closure.hpp"
#include "ekfslam/loop/step_log.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"

namespace ekfslam::loop {

class LoopClosingEstimator : public pipeline::Estimator {
 public:
  LoopClosingEstimator(const frontend::VroConfig& vro, const pipeline::EkfSlamConfig& ekf,
                       const LoopClosureConfig& loop, const core::Pose& T_world_cam0,
                       std::uint64_t seed);

  std::string name() const override { return "ekf-fr-lc"; }
  /// The filter's step on the frame; a new keyframe then takes the strongest of the features
  /// the filter extracted (EkfSlamEstimator::current_features, read in place). The step's
  /// loops_accepted names the earlier steps of the loops accepted at it.
  pipeline::StepResult process(const io::Frame& frame) override;
  /// The filter's map, corrected like the pose.
  std::vector<pipeline::MapFeature> map() const override;

  /// The same step on features extracted elsewhere (EkfSlamEstimator::process_features).
  pipeline::StepResult process_features(double timestamp, frontend::FrameFeatures features,
                                        const camera::PinholeCamera& camera);

  /// Every step so far, each in its latest keyframe's node as the graph has it now.
  io::Trajectory optimized_trajectory() const;
  /// Every step so far as the filter estimated it, uncorrected: ekf-fr's trajectory.
  io::Trajectory filter_trajectory() const;
  /// Every loop candidate examined so far (loops.jsonl), but those handed to a sink.
  const std::vector<LoopCandidate>& candidates() const { return candidates_; }
  /// Every loop candidate examined from now on goes to `sink` as it is made and is not kept
  /// (loop_outputs.hpp streams loops.jsonl so; the memory then does not grow with them).
  using CandidateSink = std::function<void(const LoopCandidate&)>;
  void set_candidate_sink(CandidateSink sink) { sink_ = std::move(sink); }
  bool has_candidate_sink() const { return static_cast<bool>(sink_); }
  /// Candidates examined so far, kept or handed to the sink.
  std::size_t candidate_count() const { return candidate_count_; }
  const LoopClosure& loop_closure() const { return loop_; }
  /// Milliseconds spent in keyframes, loop detection and optimization (not in the filter's
  /// step).
  double loop_ms() const { return loop_ms_; }
  /// Filter processes that ended (resets and restarts) so far.
  std::size_t ended_processes() const { return ended_processes_; }

 private:
  /// What the reset link needs of a process that ended (no map: it is not kept).
  struct EndedProcess {
    core::Pose T_world_anchor;
    core::Pose T_world_cam;
    Mat7 pose_covariance = Mat7::Zero();
  };
  pipeline::StepResult after_filter_step(pipeline::StepResult step,
                                         const frontend::FrameFeatures& features);
  /// The ended processes of this step into the pending edge (from the last keyframe to the
  /// running process's anchor).
  void link_ended_processes();
  /// Returns the loop candidates the keyframe examined.
  std::vector<LoopCandidate> add_keyframe(const pipeline::StepResult& step,
                                          const frontend::FrameFeatures& features);

  pipeline::EkfSlamEstimator filter_;
  LoopClosure loop_;
  std::vector<EndedProcess> ended_;  ///< set by the filter's hook in a step
  std::size_t ended_processes_ = 0;
  std::size_t process_ = 0;  ///< index of the running filter process
  // The last keyframe: its pose relative to its process's anchor and that pose's covariance.
  std::optional<core::Pose> T_world_last_keyframe_;  ///< online
  core::Pose T_anchor_last_keyframe_;
  Mat6 C_anchor_last_keyframe_ = Mat6::Zero();
  /// Set when processes ended since the last keyframe: the last keyframe → the running
  /// process's anchor, with its covariance.
  std::optional<RelativePose> last_keyframe_to_anchor_;
  /// What the trajectories need of every step, in a temporary file (step_log.hpp).
  StepLog steps_;
  std::vector<LoopCandidate> candidates_;
  CandidateSink sink_;
  std::size_t candidate_count_ = 0;
  double loop_ms_ = 0.0;
};

/// The pose covariance (7×7 over [r, q]) of T' = T_c ∘ T for a constant correction T_c.
Mat7 corrected_pose_covariance(const core::Pose& T_c, const Mat7& P);

}  // namespace ekfslam::loop
