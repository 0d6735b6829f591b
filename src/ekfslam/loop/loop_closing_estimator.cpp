#include "ekfslam/loop/loop_closing_estimator.hpp"

#include <utility>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/stopwatch.hpp"

namespace ekfslam::loop {

Mat7 corrected_pose_covariance(const core::Pose& T_c, const Mat7& P) {
  // r' = R_c r + t_c, q' = q_c ⊗ q: J = diag(R_c, L(q_c)).
  Mat4 J_q;
  core::quat_multiply(T_c.q, core::quat_identity(), nullptr, &J_q);
  Mat7 J = Mat7::Zero();
  J.topLeftCorner<3, 3>() = T_c.rotation();
  J.bottomRightCorner<4, 4>() = J_q;
  const Mat7 C = J * P * J.transpose();
  return 0.5 * (C + C.transpose());
}

LoopClosingEstimator::LoopClosingEstimator(const frontend::VroConfig& vro,
                                           const pipeline::EkfSlamConfig& ekf,
                                           const LoopClosureConfig& loop,
                                           const core::Pose& T_world_cam0, std::uint64_t seed)
    // The filter draws from `seed` as ekf-fr does (same trajectory before any loop); the
    // loop closure's RANSAC and bootstrap from a stream of its own.
    : filter_(vro, ekf, T_world_cam0, seed, /*with_reset=*/true),
      loop_(loop, core::splitmix64(seed ^ 0x6c6f6f70ULL)) {
  loop_.start(T_world_cam0);
  filter_.set_process_observer([this](const pipeline::FilterProcess& ended) { ended_ = ended; });
}

pipeline::StepResult LoopClosingEstimator::process(const io::Frame& frame) {
  filter_.set_record_features(records_features());
  return after_filter_step(filter_.process(frame));
}

pipeline::StepResult LoopClosingEstimator::process_features(double timestamp,
                                                            frontend::FrameFeatures features,
                                                            const camera::PinholeCamera& camera) {
  return after_filter_step(filter_.process_features(timestamp, std::move(features), camera));
}

pipeline::StepResult LoopClosingEstimator::after_filter_step(pipeline::StepResult step) {
  if (ended_) {
    // A process ended in this step: its submap, the link, loop detection (and optimization).
    const auto t0 = core::now();
    const core::Pose T_world_next_anchor = filter_.current_process().T_world_anchor;
    std::vector<LoopCandidate> found = loop_.close_submap(*ended_, keyframes_, T_world_next_anchor);
    candidates_.insert(candidates_.end(), found.begin(), found.end());
    keyframes_.clear();
    ended_.reset();
    loop_ms_ += core::ms_since(t0);
  }
  const std::size_t node = loop_.graph().node_count() - 1;
  const core::Pose T_world_anchor_online = filter_.current_process().T_world_anchor;
  keyframes_.push_back({steps_.size(), step.timestamp, step.T_world_cam});
  steps_.push_back({node, step.timestamp,
                    core::compose(core::inverse(T_world_anchor_online), step.T_world_cam)});
  if (loop_.accepted_loops() == 0) {
    return step;  // no loop yet: the graph is the filter's chain, ekf-fr exactly
  }
  const core::Pose correction = loop_.correction();
  step.T_world_cam = core::compose(correction, step.T_world_cam);
  if (step.pose_covariance) {
    step.pose_covariance = corrected_pose_covariance(correction, *step.pose_covariance);
  }
  return step;
}

std::vector<pipeline::MapFeature> LoopClosingEstimator::map() const {
  std::vector<pipeline::MapFeature> features = filter_.map();
  if (loop_.accepted_loops() == 0) {
    return features;
  }
  const core::Pose correction = loop_.correction();
  const Mat3 R = correction.rotation();
  for (pipeline::MapFeature& f : features) {
    f.p_world_feature = correction.transform(f.p_world_feature);
    f.covariance = R * f.covariance * R.transpose();
  }
  return features;
}

io::Trajectory LoopClosingEstimator::optimized_trajectory() const {
  io::Trajectory trajectory;
  trajectory.reserve(steps_.size());
  for (const StepRecord& s : steps_) {
    trajectory.push_back({s.timestamp, core::compose(loop_.graph().pose(s.node), s.T_anchor_cam)});
  }
  return trajectory;
}

}  // namespace ekfslam::loop
