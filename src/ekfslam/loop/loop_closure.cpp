#include "ekfslam/loop/loop_closure.hpp"

#include <Eigen/Cholesky>
#include <limits>
#include <optional>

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

}  // namespace

Mat6 compound_covariance(const core::Pose& T_a_b, const Mat6& C_ab, const core::Pose& T_b_c,
                         const Mat6& C_bc) {
  const Mat3 R_ab = T_a_b.rotation();
  Mat6 J_ab = Mat6::Identity();
  J_ab.topRightCorner<3, 3>() = -R_ab * core::skew(T_b_c.t);
  J_ab.bottomRightCorner<3, 3>() = T_b_c.rotation().transpose();
  Mat6 J_bc = Mat6::Identity();
  J_bc.topLeftCorner<3, 3>() = R_ab;
  const Mat6 C = J_ab * C_ab * J_ab.transpose() + J_bc * C_bc * J_bc.transpose();
  return 0.5 * (C + C.transpose());
}

LoopClosure::LoopClosure(const LoopClosureConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  require_config(config_.reach_probability > 0.0 && config_.reach_probability < 1.0,
                 "loop.reach_probability", "in (0, 1)", config_.reach_probability);
  require_config(config_.nis_probability > 0.0 && config_.nis_probability < 1.0,
                 "loop.nis_probability", "in (0, 1)", config_.nis_probability);
  require_config(config_.view_radius_m >= 0.0, "loop.view_radius_m", ">= 0", config_.view_radius_m);
  require_config(config_.min_submap_separation >= 1, "loop.min_submap_separation", ">= 1",
                 static_cast<double>(config_.min_submap_separation));
  require_config(config_.min_inlier_ratio >= 0.0 && config_.min_inlier_ratio <= 1.0,
                 "loop.min_inlier_ratio", "in [0, 1]", config_.min_inlier_ratio);
  reach_gate_ = core::chi_square_quantile(config_.reach_probability, 3.0);
  nis_gate_ = core::chi_square_quantile(config_.nis_probability, 6.0);
}

void LoopClosure::start(const core::Pose& T_world_anchor) {
  graph_ = PoseGraph{};
  graph_.add_node(T_world_anchor);
  online_anchors_ = {T_world_anchor};
  submaps_.clear();
  links_.clear();
  accepted_ = 0;
  optimizations_.clear();
}

core::Pose LoopClosure::correction() const {
  if (online_anchors_.empty()) {
    return {};
  }
  const std::size_t current = online_anchors_.size() - 1;
  return core::compose(graph_.pose(current), core::inverse(online_anchors_[current]));
}

Mat6 LoopClosure::chain_covariance(std::size_t earlier, std::size_t later) const {
  core::Pose T = {};
  Mat6 C = Mat6::Zero();
  for (std::size_t i = earlier; i < later; ++i) {
    C = compound_covariance(T, C, links_[i].T_previous_next, links_[i].covariance);
    T = core::compose(T, links_[i].T_previous_next);
  }
  return C;
}

std::vector<LoopCandidate> LoopClosure::close_submap(const pipeline::FilterProcess& ended,
                                                     const std::vector<WorldKeyframe>& keyframes,
                                                     const core::Pose& T_world_next_anchor) {
  if (online_anchors_.empty()) {
    start(ended.T_world_anchor);
  }
  const std::size_t id = submaps_.size();
  submaps_.push_back(make_submap(id, ended, keyframes));
  const SubmapLink link = make_link(ended, T_world_next_anchor);
  links_.push_back(link);
  // The next anchor: its online pose, and in the graph where the (optimized) chain puts it.
  online_anchors_.push_back(T_world_next_anchor);
  const std::size_t next = graph_.add_node(core::compose(graph_.pose(id), link.T_previous_next));
  graph_.add_edge({id, next, link.T_previous_next, information_from_covariance(link.covariance),
                   EdgeKind::odometry});

  std::vector<LoopCandidate> candidates;
  const std::size_t edges_before = graph_.edges().size();
  const Submap& later = submaps_.back();
  bool any_accepted = false;
  for (std::size_t i = 0; i + config_.min_submap_separation <= id; ++i) {
    LoopCandidate c = test_candidate(submaps_[i], later);
    if (c.reason == "unreachable") {
      continue;  // not logged: most pairs are far apart
    }
    if (c.accepted) {  // test_candidate added its loop edge
      any_accepted = true;
      ++accepted_;
    }
    candidates.push_back(c);
  }
  if (any_accepted) {
    // Two solves. A robust loss judges a loop by its own tight covariance, so from the
    // drifted graph a correct loop looks like an outlier and Cauchy's weight would freeze
    // it. The new loops passed the NIS gate against the graph's prediction: the first solve
    // takes them at full weight (the earlier loops robust), the second makes every loop
    // robust again from there, so a loop that disagrees with the others loses its weight.
    for (std::size_t e = edges_before; e < graph_.edges().size(); ++e) {
      graph_.set_edge_robust(e, false);
    }
    PoseGraphSummary first = graph_.optimize(config_.graph);
    for (std::size_t e = edges_before; e < graph_.edges().size(); ++e) {
      graph_.set_edge_robust(e, true);
    }
    PoseGraphSummary second = graph_.optimize(config_.graph);
    second.iterations += first.iterations;
    second.initial_cost = first.initial_cost;
    second.solve_ms += first.solve_ms;
    second.usable = first.usable && second.usable;
    optimizations_.push_back(second);
  }
  return candidates;
}

LoopCandidate LoopClosure::test_candidate(const Submap& earlier, const Submap& later) {
  LoopCandidate c;
  c.earlier = earlier.id;
  c.later = later.id;
  // (1) Reachable: the predicted offset of the anchors within the chain's uncertainty.
  const core::Pose T_predicted =
      core::compose(core::inverse(graph_.pose(earlier.id)), graph_.pose(later.id));
  const Mat6 C_chain = chain_covariance(earlier.id, later.id);
  const Mat3 C_reach = C_chain.topLeftCorner<3, 3>() +
                       config_.view_radius_m * config_.view_radius_m * Mat3::Identity();
  c.reach_d2 = mahalanobis2<3>(T_predicted.t, C_reach);
  if (!(c.reach_d2 < reach_gate_)) {
    c.reason = "unreachable";
    return c;
  }
  // (2) Alike: mutual nearest descriptor matches of the two maps' features.
  if (earlier.descriptors.empty() || later.descriptors.empty() ||
      earlier.descriptors.kind() != later.descriptors.kind() ||
      earlier.descriptors.dimension() != later.descriptors.dimension()) {
    c.reason = "too_few_matches";
    return c;
  }
  const std::vector<frontend::Match> matches =
      frontend::match_descriptors(earlier.descriptors, later.descriptors, config_.match);
  c.matches = matches.size();
  if (c.matches < config_.min_matches) {
    c.reason = "too_few_matches";
    return c;
  }
  // (3) Verified: 3-point RANSAC on the matched points, later's anchor frame → earlier's.
  std::vector<Vec3> src, dst;
  std::vector<Mat3> src_cov, dst_cov;
  for (const frontend::Match& m : matches) {
    dst.push_back(earlier.p_anchor_features[m.previous]);
    dst_cov.push_back(earlier.feature_covariances[m.previous]);
    src.push_back(later.p_anchor_features[m.current]);
    src_cov.push_back(later.feature_covariances[m.current]);
  }
  const frontend::RansacResult ransac =
      frontend::ransac_rigid_transform(src, dst, config_.ransac, rng_);
  c.inliers = ransac.inliers.size();
  c.inlier_rms_m = ransac.inlier_rms_m;
  if (!ransac.ok()) {
    c.reason =
        ransac.status == frontend::RansacStatus::too_few_inliers ? "too_few_inliers" : "ransac";
    return c;
  }
  if (static_cast<double>(c.inliers) < config_.min_inlier_ratio * static_cast<double>(c.matches)) {
    c.reason = "too_few_inliers";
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
    c.reason = "no_covariance";
    return c;
  }
  const Mat6 C_loop = core::minimal_pose_covariance(ransac.T_dst_src.q, *Q);
  // The NIS of the loop constraint against the graph's prediction (edge coordinates).
  const Vec6 e = core::minimal_pose_error(ransac.T_dst_src, T_predicted);
  c.nis = mahalanobis2<6>(e, C_chain + C_loop);
  if (!(c.nis < nis_gate_)) {
    c.reason = "nis";
    return c;
  }
  c.accepted = true;
  c.reason = "accepted";
  graph_.add_edge({earlier.id, later.id, ransac.T_dst_src, information_from_covariance(C_loop),
                   EdgeKind::loop});
  return c;
}

}  // namespace ekfslam::loop
