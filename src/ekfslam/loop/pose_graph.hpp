#pragma once
// A pose graph (docs/loop_closure.md): nodes are poses T_world_node, edges relative-pose
// measurements T_from_to with their 6×6 information in the minimal coordinates of
// relative_pose_error.hpp. Odometry edges link consecutive keyframes (their online relative
// pose, loop_closure.hpp); loop edges come from a verified loop and carry a robust loss, so that
// one wrong loop cannot pull the whole graph. Optimized with Ceres: SE(3) poses on the manifold R³
// × S³ (EigenQuaternionManifold), the first node fixed (the gauge).

#include <cstddef>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/loop/loop_config.hpp"

namespace ekfslam::loop {

enum class EdgeKind { odometry, loop };

struct PoseGraphEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  core::Pose T_from_to;  ///< the measurement
  /// Information (inverse covariance) of the measurement over [δt (frame `from`); δθ].
  Mat6 information = Mat6::Identity();
  EdgeKind kind = EdgeKind::odometry;
  /// A loop edge gets PoseGraphConfig::loop_loss unless this is false (odometry edges never).
  bool robust = true;
};

struct PoseGraphSummary {
  bool usable = false;  ///< Ceres ended with a usable solution
  int iterations = 0;
  double initial_cost = 0.0;  ///< ½ Σ ρ(‖Lᵀe‖²) before
  double final_cost = 0.0;    ///< and after
  double solve_ms = 0.0;
};

class PoseGraph {
 public:
  /// Adds a node at its initial estimate; returns its index.
  std::size_t add_node(const core::Pose& T_world_node);
  /// Throws InputError for an unknown node or an information that is not symmetric
  /// positive definite.
  void add_edge(const PoseGraphEdge& edge);
  /// Fixes or frees a node (node 0 is fixed unless freed: the gauge).
  void set_fixed(std::size_t node, bool fixed);

  std::size_t node_count() const { return poses_.size(); }
  const core::Pose& pose(std::size_t node) const { return poses_.at(node); }
  void set_pose(std::size_t node, const core::Pose& T_world_node);
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  void set_edge_robust(std::size_t edge, bool robust) { edges_.at(edge).robust = robust; }
  /// Replaces an edge's measurement and information (checked as add_edge's).
  void set_edge_measurement(std::size_t edge, const core::Pose& T_from_to, const Mat6& information);
  /// Removes the last edge; the last node, which must have no edge left. Throw
  /// std::logic_error otherwise (or when there is none).
  void pop_edge();
  void pop_node();

  /// eᵀ Ω e of edge `edge` at the current poses (its squared Mahalanobis error, χ²₆ for a
  /// consistent measurement at the optimum).
  double edge_chi2(std::size_t edge) const;

  /// Optimizes the poses in place (Levenberg–Marquardt, sparse Cholesky).
  PoseGraphSummary optimize(const PoseGraphConfig& config);

 private:
  std::vector<core::Pose> poses_;
  std::vector<bool> fixed_;
  std::vector<PoseGraphEdge> edges_;
};

/// The information of a covariance over [δt; δθ]: its inverse by a Cholesky solve. Throws
/// InputError when the covariance is not symmetric positive definite.
Mat6 information_from_covariance(const Mat6& covariance);

}  // namespace ekfslam::loop
