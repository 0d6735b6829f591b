#include "ekfslam/loop/loop_closing_estimator.hpp"

#include <utility>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/loop/process_link.hpp"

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
  filter_.set_process_observer([this](const pipeline::FilterProcess& ended) {
    ended_.push_back({ended.T_world_anchor, ended.T_world_cam, ended.pose_covariance});
  });
}

pipeline::StepResult LoopClosingEstimator::process(const io::Frame& frame) {
  filter_.set_record_features(records_features());
  pipeline::StepResult step = filter_.process(frame);
  return after_filter_step(std::move(step), filter_.current_features());
}

pipeline::StepResult LoopClosingEstimator::process_features(double timestamp,
                                                            frontend::FrameFeatures features,
                                                            const camera::PinholeCamera& camera) {
  pipeline::StepResult step = filter_.process_features(timestamp, std::move(features), camera);
  return after_filter_step(std::move(step), filter_.current_features());
}

void LoopClosingEstimator::link_ended_processes() {
  for (std::size_t m = 0; m < ended_.size(); ++m) {
    ++ended_processes_;
    ++process_;
    if (!T_world_last_keyframe_) {
      continue;  // no keyframe yet: nothing to link
    }
    const EndedProcess& e = ended_[m];
    const core::Pose T_world_next_anchor = m + 1 < ended_.size()
                                               ? ended_[m + 1].T_world_anchor
                                               : filter_.current_process().T_world_anchor;
    const RelativePose link = make_link(
        {e.T_world_anchor, e.T_world_cam, e.pose_covariance, {}, {}}, T_world_next_anchor);
    RelativePose pending;
    if (last_keyframe_to_anchor_) {
      // An earlier reset since the keyframe: the whole link is the increment.
      pending.T_a_b = core::compose(last_keyframe_to_anchor_->T_a_b, link.T_a_b);
      pending.covariance =
          compound_covariance(last_keyframe_to_anchor_->T_a_b, last_keyframe_to_anchor_->covariance,
                              link.T_a_b, link.covariance);
    } else {
      // The keyframe is in the process that ended: its increment to the process's last pose.
      pending.T_a_b = core::compose(core::inverse(T_anchor_last_keyframe_), link.T_a_b);
      pending.covariance = covariance_between(T_anchor_last_keyframe_, C_anchor_last_keyframe_,
                                              link.T_a_b, link.covariance);
    }
    last_keyframe_to_anchor_ = pending;
  }
  ended_.clear();
}

std::vector<LoopCandidate> LoopClosingEstimator::add_keyframe(
    const pipeline::StepResult& step, const frontend::FrameFeatures& features) {
  const pipeline::FilterProcess running = filter_.current_process();
  const core::Pose T_anchor_cam =
      core::compose(core::inverse(running.T_world_anchor), step.T_world_cam);
  const Mat6 C_anchor_cam = relative_pose_covariance(running.T_world_anchor, running.T_world_cam,
                                                     running.pose_covariance);
  Mat6 C_previous = Mat6::Identity();
  if (T_world_last_keyframe_) {
    C_previous =
        last_keyframe_to_anchor_
            ? compound_covariance(last_keyframe_to_anchor_->T_a_b,
                                  last_keyframe_to_anchor_->covariance, T_anchor_cam, C_anchor_cam)
            : covariance_between(T_anchor_last_keyframe_, C_anchor_last_keyframe_, T_anchor_cam,
                                 C_anchor_cam);
  }
  Keyframe keyframe = make_keyframe(features, step.T_world_cam, loop_.config().keyframes);
  keyframe.step = steps_.size();  // this step's record comes after
  keyframe.timestamp = step.timestamp;
  keyframe.process = process_;
  std::vector<LoopCandidate> found = loop_.add_keyframe(std::move(keyframe), C_previous);
  T_world_last_keyframe_ = step.T_world_cam;
  T_anchor_last_keyframe_ = T_anchor_cam;
  C_anchor_last_keyframe_ = C_anchor_cam;
  last_keyframe_to_anchor_.reset();
  return found;
}

pipeline::StepResult LoopClosingEstimator::after_filter_step(
    pipeline::StepResult step, const frontend::FrameFeatures& features) {
  const auto t0 = core::now();
  const std::size_t optimizations_before = loop_.optimizations().size();
  link_ended_processes();
  const bool due =
      !T_world_last_keyframe_ ||
      moved_enough(*T_world_last_keyframe_, step.T_world_cam, loop_.config().keyframes);
  if (due && features.keypoints.size() >= loop_.config().min_matches) {
    const std::vector<LoopCandidate> found = add_keyframe(step, features);
    for (const LoopCandidate& c : found) {
      if (c.accepted()) {
        step.loops_accepted.push_back(c.earlier_step);
      }
      if (sink_) {
        sink_(c);
      } else {
        candidates_.push_back(c);
      }
    }
    candidate_count_ += found.size();
  }
  const double ms = core::ms_since(t0);
  loop_ms_ += ms;
  double optimize_ms = 0.0;
  for (std::size_t i = optimizations_before; i < loop_.optimizations().size(); ++i) {
    optimize_ms += loop_.optimizations()[i].solve_ms;
  }
  // Loop closure's time, the pose graph's solves apart from the rest (keyframes, candidates,
  // verification): the solves are what a second thread could take.
  step.ms_per_stage.emplace_back("loop_detection", ms - optimize_ms);
  step.ms_per_stage.emplace_back("loop_optimization", optimize_ms);
  StepRecord record{step.timestamp, StepRecord::no_node, step.T_world_cam, step.T_world_cam};
  if (loop_.keyframe_count() > 0) {
    const std::size_t node = loop_.newest_node();
    if (node >= StepRecord::no_node) {
      throw std::length_error("ekf-fr-lc: more graph nodes than a step record can name");
    }
    record.node = static_cast<std::uint32_t>(node);
    record.T_node_cam = core::compose(
        loop_.newest_offset(),
        core::compose(core::inverse(loop_.newest_keyframe().T_world_cam), step.T_world_cam));
  }
  steps_.push_back(record);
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
  const PoseGraph& graph = loop_.final_graph();  // the loops that waited solved too
  io::Trajectory trajectory;
  trajectory.reserve(steps_.size());
  steps_.for_each([&](const StepRecord& s) {
    trajectory.push_back({s.timestamp, s.node == StepRecord::no_node
                                           ? s.T_node_cam
                                           : core::compose(graph.pose(s.node), s.T_node_cam)});
  });
  return trajectory;
}

io::Trajectory LoopClosingEstimator::filter_trajectory() const {
  io::Trajectory trajectory;
  trajectory.reserve(steps_.size());
  steps_.for_each([&](const StepRecord& s) { trajectory.push_back({s.timestamp, s.T_world_cam}); });
  return trajectory;
}

}  // namespace ekfslam::loop
