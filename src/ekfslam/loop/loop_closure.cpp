#include "ekfslam/loop/loop_closure.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::loop {
namespace {

/// xᵀ A⁻¹ x by a Cholesky solve; infinity when A is not positive definite.
template <int N>
double mahalanobis2(const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& A) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(0.5 * (A + A.transpose()));
  if (llt.info() != Eigen::Success) {
    return std::numeric_limits<double>::infinity();
  }
  return x.dot(llt.solve(x));
}

/// Two solves of `graph`, the edges from `edges_before` on taken as new. A robust loss judges
/// a loop by its own tight covariance, so from the drifted graph a correct loop looks like an
/// outlier and Cauchy's weight would freeze it. The new loops passed the NIS gate against the
/// graph's prediction: the first solve takes them at full weight (the earlier loops robust),
/// the second makes every loop robust again from there, so a loop that disagrees with the
/// others loses its weight. (The new loops: those since the last solve, the ones that waited
/// for it included.)
PoseGraphSummary solve_with_new_loops(PoseGraph& graph, std::size_t edges_before,
                                      const PoseGraphConfig& config) {
  for (std::size_t e = edges_before; e < graph.edges().size(); ++e) {
    graph.set_edge_robust(e, false);
  }
  const PoseGraphSummary first = graph.optimize(config);
  for (std::size_t e = edges_before; e < graph.edges().size(); ++e) {
    graph.set_edge_robust(e, true);
  }
  PoseGraphSummary second = graph.optimize(config);
  second.iterations += first.iterations;
  second.initial_cost = first.initial_cost;
  second.solve_ms += first.solve_ms;
  second.usable = first.usable && second.usable;
  return second;
}

}  // namespace

const char* to_string(CandidateOutcome outcome) {
  switch (outcome) {
    case CandidateOutcome::accepted:
      return "accepted";
    case CandidateOutcome::too_few_matches:
      return "too_few_matches";
    case CandidateOutcome::ransac:
      return "ransac";
    case CandidateOutcome::too_few_inliers:
      return "too_few_inliers";
    case CandidateOutcome::no_covariance:
      return "no_covariance";
    case CandidateOutcome::nis:
      return "nis";
  }
  return "unknown";
}

LoopClosure::LoopClosure(const LoopClosureConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  require_config(config_.reach_probability > 0.0 && config_.reach_probability < 1.0,
                 "loop.reach_probability", "in (0, 1)", config_.reach_probability);
  require_config(config_.nis_probability > 0.0 && config_.nis_probability < 1.0,
                 "loop.nis_probability", "in (0, 1)", config_.nis_probability);
  require_config(config_.view_radius_m >= 0.0, "loop.view_radius_m", ">= 0", config_.view_radius_m);
  require_config(config_.chain_covariance_scale >= 1.0, "loop.chain_covariance_scale", ">= 1",
                 config_.chain_covariance_scale);
  require_config(config_.view_angle_rad > 0.0, "loop.view_angle_rad", "> 0",
                 config_.view_angle_rad);
  require_config(config_.min_keyframe_separation >= 1, "loop.min_keyframe_separation", ">= 1",
                 static_cast<double>(config_.min_keyframe_separation));
  require_config(config_.min_inlier_ratio >= 0.0 && config_.min_inlier_ratio <= 1.0,
                 "loop.min_inlier_ratio", "in [0, 1]", config_.min_inlier_ratio);
  require_config(config_.keyframes.translation_m > 0.0, "loop.keyframes.translation_m", "> 0",
                 config_.keyframes.translation_m);
  require_config(config_.keyframes.rotation_rad > 0.0, "loop.keyframes.rotation_rad", "> 0",
                 config_.keyframes.rotation_rad);
  require_config(config_.keyframes.max_keypoints >= 3, "loop.keyframes.max_keypoints", ">= 3",
                 static_cast<double>(config_.keyframes.max_keypoints));
  reach_gate_ = core::chi_square_quantile(config_.reach_probability, 3.0);
  nis_gate_ = core::chi_square_quantile(config_.nis_probability, 6.0);
  require_config(config_.max_loops_per_keyframe >= 1, "loop.max_loops_per_keyframe", ">= 1",
                 static_cast<double>(config_.max_loops_per_keyframe));
  require_config(config_.solve_probability >= 0.0 && config_.solve_probability < 1.0,
                 "loop.solve_probability", "in [0, 1)", config_.solve_probability);
  solve_gate_ = config_.solve_probability > 0.0
                    ? core::chi_square_quantile(config_.solve_probability, 6.0)
                    : 0.0;
}

std::size_t LoopClosure::index_of(std::size_t id) const {
  const auto found = std::lower_bound(keyframes_.begin(), keyframes_.end(), id,
                                      [](const Keyframe& k, std::size_t i) { return k.id < i; });
  if (found == keyframes_.end() || found->id != id) {
    throw std::out_of_range("LoopClosure: keyframe " + std::to_string(id) + " is not kept");
  }
  return static_cast<std::size_t>(found - keyframes_.begin());
}

core::Pose LoopClosure::keyframe_pose(std::size_t keyframe, const PoseGraph& graph) const {
  const Placement& p = placements_[index_of(keyframe)];
  return p.merged ? core::compose(graph.pose(p.node), p.offset) : graph.pose(p.node);
}

const Keyframe& LoopClosure::newest_keyframe() const {
  if (keyframes_.empty()) {
    throw std::logic_error("LoopClosure::newest_keyframe: no keyframe yet");
  }
  return keyframes_.back();
}

std::size_t LoopClosure::newest_node() const {
  static_cast<void>(newest_keyframe());  // throws before the first
  return placements_.back().node;
}

core::Pose LoopClosure::newest_offset() const {
  static_cast<void>(newest_keyframe());
  return placements_.back().offset;
}

core::Pose LoopClosure::correction() const {
  if (keyframes_.empty()) {
    return {};
  }
  return core::compose(keyframe_pose(keyframes_.back().id, graph_),
                       core::inverse(keyframes_.back().T_world_cam));
}

std::vector<LoopCandidate> LoopClosure::add_keyframe(Keyframe keyframe, const Mat6& C_previous) {
  final_graph_.reset();  // the graph changes
  const std::size_t id = keyframe_count_++;
  keyframe.id = id;
  keyframe_bytes_ += keyframe.memory_bytes();
  if (id == 0) {
    // node 0: fixed
    placements_.push_back(Placement{graph_.add_node(keyframe.T_world_cam), core::Pose{}, false});
    chain_ = ChainCovariance(keyframe.T_world_cam);
    mark_if_candidate(keyframe);
    keyframes_.push_back(std::move(keyframe));
    return {};
  }
  // The odometry edge: the online relative pose, and in the graph where the (optimized)
  // chain puts the new keyframe. From a merged keyframe the edge starts at its node, through
  // its offset, and carries the loop it was merged by (robust, as a loop edge).
  RelativePose link;
  link.T_a_b = core::compose(core::inverse(keyframes_.back().T_world_cam), keyframe.T_world_cam);
  link.covariance = usable_covariance(0.5 * (C_previous + C_previous.transpose()));
  const Placement previous = placements_.back();
  const RelativePose in =
      previous.merged ? compose({previous.offset, newest_offset_covariance_}, link) : link;
  const std::size_t node = graph_.add_node(core::compose(graph_.pose(previous.node), in.T_a_b));
  graph_.add_edge({previous.node, node, in.T_a_b, information_from_covariance(in.covariance),
                   previous.merged ? EdgeKind::loop : EdgeKind::odometry});
  if (previous.merged) {
    // Linked: nothing needs the merged keyframe any more (its steps were recorded relative
    // to its node), so memory grows with the places, not the laps.
    keyframe_bytes_ -= keyframes_.back().memory_bytes();
    keyframes_.pop_back();
    placements_.pop_back();
  }
  placements_.push_back(Placement{node, core::Pose{}, false});
  newest_offset_covariance_.setZero();
  chain_.append(keyframe.T_world_cam, link.covariance);
  mark_if_candidate(keyframe);
  keyframes_.push_back(std::move(keyframe));

  std::vector<LoopCandidate> candidates;
  bool solve = false;
  std::size_t accepted_here = 0;
  Mat6 C_loop = Mat6::Identity();
  for (const Reachable& r : reachable_keyframes()) {
    if (accepted_here == config_.max_loops_per_keyframe) {
      break;
    }
    LoopCandidate c = test_candidate(r, C_loop);
    if (c.accepted()) {  // test_candidate added its loop edge
      ++accepted_;
      ++accepted_here;
      solve = solve || !(c.graph_nis < solve_gate_);
    }
    candidates.push_back(c);
  }
  handle_revisit(candidates, in, previous.node, C_loop);
  if (solve) {
    optimize();
  }
  return candidates;
}

void LoopClosure::mark_if_candidate(const Keyframe& keyframe) {
  if (keyframe.has_appearance()) {
    candidate_marks_.emplace_back(keyframe.id, chain_.last());
  }
}

void LoopClosure::handle_revisit(const std::vector<LoopCandidate>& candidates,
                                 const RelativePose& in, std::size_t in_from, const Mat6& C_loop) {
  if (!config_.release_revisits) {
    return;
  }
  const auto is_revisit = [&](const LoopCandidate& c) {
    return c.accepted() && !moved_enough(core::Pose{}, c.T_earlier_later, config_.keyframes);
  };
  const auto revisit = std::find_if(candidates.begin(), candidates.end(), is_revisit);
  if (revisit == candidates.end()) {
    return;
  }
  Keyframe& newest = keyframes_.back();
  keyframe_bytes_ -= newest.memory_bytes();
  newest.release_appearance();
  if (!candidate_marks_.empty() && candidate_marks_.back().first == newest.id) {
    candidate_marks_.pop_back();  // no longer a candidate
  }
  keyframe_bytes_ += newest.memory_bytes();
  ++released_;
  const auto accepted = std::count_if(candidates.begin(), candidates.end(),
                                      [](const LoopCandidate& c) { return c.accepted(); });
  if (config_.merge_revisits && accepted == 1) {
    merge_newest(*revisit, in, in_from, C_loop);
  }
}

void LoopClosure::merge_newest(const LoopCandidate& c, const RelativePose& in, std::size_t from,
                               const Mat6& C_loop) {
  // The newest node's edges are the last two: `in` from the previous keyframe's node `from`,
  // and the loop from the earlier keyframe's node (an own node: it had keypoints).
  const Placement& earlier = placements_[index_of(c.earlier)];
  const std::size_t to = earlier.node;
  if (earlier.merged || placements_.back().node + 1 != graph_.node_count() ||
      graph_.edges().size() < 2 || graph_.edges().back().kind != EdgeKind::loop) {
    throw std::logic_error("LoopClosure::merge_newest: the newest keyframe is not mergeable");
  }
  graph_.pop_edge();  // the loop
  graph_.pop_edge();  // in
  graph_.pop_node();
  const RelativePose loop{c.T_earlier_later, C_loop};
  placements_.back() = {to, loop.T_a_b, true};
  newest_offset_covariance_ = loop.covariance;
  ++merged_;
  if (from == to) {
    return;  // the previous keyframe is at this place too: nothing links two nodes
  }
  const RelativePose edge = compose(in, invert(loop));
  const Mat6 information = information_from_covariance(usable_covariance(edge.covariance));
  const auto key = std::make_pair(from, to);
  const auto found = merged_edges_.find(key);
  if (found == merged_edges_.end()) {
    merged_edges_.emplace(key, graph_.edges().size());
    graph_.add_edge({from, to, edge.T_a_b, information, EdgeKind::loop});
    return;
  }
  PoseGraphEdge fused = graph_.edges()[found->second];
  fuse_measurements(fused.T_from_to, fused.information, edge.T_a_b, information);
  graph_.set_edge_measurement(found->second, fused.T_from_to, fused.information);
  fused_since_solve_ = true;
}

std::vector<LoopClosure::Reachable> LoopClosure::reachable_keyframes() {
  // The chain's covariance of T_i_j for every earlier candidate i, from the odometry edges
  // (conservative after loops: it ignores them), by prefix sums (chain_covariance.hpp).
  std::vector<Reachable> reachable;
  const std::size_t j = keyframes_.back().id;
  if (j < config_.min_keyframe_separation) {
    return reachable;
  }
  const core::Pose T_world_j = keyframe_pose(j, graph_);
  const double r2 = config_.view_radius_m * config_.view_radius_m;
  for (auto mark = candidate_marks_.rbegin(); mark != candidate_marks_.rend(); ++mark) {
    const std::size_t i = mark->first;
    if (i + config_.min_keyframe_separation > j) {
      continue;  // too near along the chain
    }
    const core::Pose T_predicted =
        core::compose(core::inverse(keyframe_pose(i, graph_)), T_world_j);
    const Mat6 C_chain = config_.chain_covariance_scale * chain_.to_last(mark->second);
    const Mat3 C_reach = C_chain.topLeftCorner<3, 3>() + r2 * Mat3::Identity();
    const double d2 = mahalanobis2<3>(T_predicted.t, C_reach);
    const double angle = core::rotation_angle_between(core::quat_identity(), T_predicted.q);
    const double sigma_rad = std::sqrt(std::max(0.0, C_chain.bottomRightCorner<3, 3>().trace()));
    if (d2 < reach_gate_ && angle < config_.view_angle_rad + 3.0 * sigma_rad) {
      reachable.push_back({i, d2, angle, C_chain});
    }
  }
  reachable_ += reachable.size();
  // The most reachable first; ties (none in practice) by the earlier keyframe.
  std::sort(reachable.begin(), reachable.end(), [](const Reachable& a, const Reachable& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && a.earlier < b.earlier);
  });
  std::vector<Reachable> chosen;
  for (const Reachable& r : reachable) {
    if (chosen.size() == config_.max_candidates) {
      break;
    }
    const bool spaced = std::all_of(chosen.begin(), chosen.end(), [&](const Reachable& c) {
      const std::size_t gap = c.earlier > r.earlier ? c.earlier - r.earlier : r.earlier - c.earlier;
      return gap >= config_.candidate_spacing;
    });
    if (spaced) {
      chosen.push_back(r);
    }
  }
  return chosen;
}

LoopCandidate LoopClosure::test_candidate(const Reachable& r, Mat6& C_loop_out) {
  const std::size_t earlier_index = index_of(r.earlier);
  const Keyframe& earlier = keyframes_[earlier_index];
  const Keyframe& later = keyframes_.back();
  LoopCandidate c;
  c.earlier = earlier.id;
  c.later = later.id;
  c.earlier_step = earlier.step;
  c.later_step = later.step;
  c.reach_d2 = r.d2;
  // (2) Alike: mutual nearest descriptor matches of the two keyframes' keypoints.
  c.outcome = CandidateOutcome::too_few_matches;
  if (earlier.descriptors.size() < config_.min_matches ||
      later.descriptors.size() < config_.min_matches) {
    return c;
  }
  const frontend::Descriptors d_earlier = earlier.descriptors.expand();
  const frontend::Descriptors d_later = later.descriptors.expand();
  if (d_earlier.kind() != d_later.kind() || d_earlier.dimension() != d_later.dimension()) {
    return c;
  }
  const std::vector<frontend::Match> matches =
      frontend::match_descriptors(d_earlier, d_later, config_.match);
  c.matches = matches.size();
  if (c.matches < config_.min_matches) {
    return c;
  }
  // (3) Verified: 3-point RANSAC on the matched points, later's camera frame → earlier's.
  std::vector<Vec3> src, dst;
  src.reserve(matches.size());
  dst.reserve(matches.size());
  for (const frontend::Match& m : matches) {
    dst.push_back(earlier.p_cam[m.previous].cast<double>());
    src.push_back(later.p_cam[m.current].cast<double>());
  }
  const frontend::RansacResult ransac =
      frontend::ransac_rigid_transform(src, dst, config_.ransac, rng_);
  c.inliers = ransac.inliers.size();
  c.inlier_rms_m = ransac.inlier_rms_m;
  if (!ransac.ok()) {
    c.outcome = ransac.status == frontend::RansacStatus::too_few_inliers
                    ? CandidateOutcome::too_few_inliers
                    : CandidateOutcome::ransac;
    return c;
  }
  if (static_cast<double>(c.inliers) < config_.min_inlier_ratio * static_cast<double>(c.matches)) {
    c.outcome = CandidateOutcome::too_few_inliers;
    return c;
  }
  c.T_earlier_later = ransac.T_dst_src;
  std::vector<Vec3> src_in, dst_in;
  for (const std::size_t k : ransac.inliers) {
    src_in.push_back(src[k]);
    dst_in.push_back(dst[k]);
  }
  const std::optional<Mat7> Q =
      frontend::bootstrap_covariance(src_in, dst_in, ransac.T_dst_src, config_.bootstrap, rng_);
  if (!Q) {
    c.outcome = CandidateOutcome::no_covariance;
    return c;
  }
  const Mat6 C_loop = usable_covariance(core::minimal_pose_covariance(ransac.T_dst_src.q, *Q));
  // The NIS of the loop constraint against the graph's prediction (edge coordinates).
  const core::Pose T_predicted = core::compose(core::inverse(keyframe_pose(earlier.id, graph_)),
                                               keyframe_pose(later.id, graph_));
  const Vec6 e = core::minimal_pose_error(ransac.T_dst_src, T_predicted);
  c.nis = mahalanobis2<6>(e, r.C_chain + C_loop);
  c.graph_nis = mahalanobis2<6>(e, C_loop);
  if (!(c.nis < nis_gate_)) {
    c.outcome = CandidateOutcome::nis;
    return c;
  }
  c.outcome = CandidateOutcome::accepted;
  graph_.add_edge({placements_[earlier_index].node, placements_.back().node, ransac.T_dst_src,
                   information_from_covariance(C_loop), EdgeKind::loop});
  C_loop_out = C_loop;
  return c;
}

void LoopClosure::optimize() {
  optimizations_.push_back(solve_with_new_loops(graph_, unsolved_edges_from_, config_.graph));
  unsolved_edges_from_ = graph_.edges().size();
  fused_since_solve_ = false;
}

bool LoopClosure::has_waiting_loops() const {
  const std::vector<PoseGraphEdge>& edges = graph_.edges();
  return fused_since_solve_ ||
         std::any_of(edges.begin() + static_cast<std::ptrdiff_t>(unsolved_edges_from_), edges.end(),
                     [](const PoseGraphEdge& e) { return e.kind == EdgeKind::loop; });
}

const PoseGraph& LoopClosure::final_graph() const {
  if (!has_waiting_loops()) {
    return graph_;
  }
  if (!final_graph_) {
    final_graph_ = graph_;
    static_cast<void>(solve_with_new_loops(*final_graph_, unsolved_edges_from_, config_.graph));
  }
  return *final_graph_;
}

}  // namespace ekfslam::loop
