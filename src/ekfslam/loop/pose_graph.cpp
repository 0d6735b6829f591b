#include "ekfslam/loop/pose_graph.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/loop/relative_pose_error.hpp"

namespace ekfslam::loop {
namespace {

Eigen::Quaterniond to_eigen(const Quat& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Quat from_eigen(const Eigen::Quaterniond& q) {
  return core::quat_normalize(Quat(q.w(), q.x(), q.y(), q.z()));
}

bool symmetric_positive_definite(const Mat6& A) {
  if (!A.allFinite() || (A - A.transpose()).norm() > 1e-9 * (1.0 + A.norm())) {
    return false;
  }
  const Eigen::LLT<Mat6> llt(A);
  return llt.info() == Eigen::Success;
}

/// Lᵀ with Ω = L Lᵀ (the whitening of relative_pose_error).
Mat6 sqrt_information_transposed(const Mat6& information) {
  const Eigen::LLT<Mat6> llt(0.5 * (information + information.transpose()));
  return llt.matrixU();
}

ceres::LossFunction* make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::huber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::cauchy:
      return new ceres::CauchyLoss(scale);
    case RobustLoss::none:
      break;
  }
  return nullptr;
}

}  // namespace

std::size_t PoseGraph::add_node(const core::Pose& T_world_node) {
  poses_.push_back(T_world_node);
  fixed_.push_back(poses_.size() == 1);
  return poses_.size() - 1;
}

void PoseGraph::add_edge(const PoseGraphEdge& edge) {
  if (edge.from >= poses_.size() || edge.to >= poses_.size() || edge.from == edge.to) {
    throw InputError("pose graph: edge " + std::to_string(edge.from) + " -> " +
                     std::to_string(edge.to) + " between unknown or equal nodes");
  }
  if (!symmetric_positive_definite(edge.information)) {
    throw InputError("pose graph: edge " + std::to_string(edge.from) + " -> " +
                     std::to_string(edge.to) + ": information not symmetric positive definite");
  }
  edges_.push_back(edge);
}

void PoseGraph::set_fixed(std::size_t node, bool fixed) {
  fixed_.at(node) = fixed;
}

void PoseGraph::set_pose(std::size_t node, const core::Pose& T_world_node) {
  poses_.at(node) = T_world_node;
}

void PoseGraph::set_edge_measurement(std::size_t edge, const core::Pose& T_from_to,
                                     const Mat6& information) {
  PoseGraphEdge& e = edges_.at(edge);
  if (!symmetric_positive_definite(information)) {
    throw InputError("pose graph: edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                     ": information not symmetric positive definite");
  }
  e.T_from_to = T_from_to;
  e.information = information;
}

void PoseGraph::pop_edge() {
  if (edges_.empty()) {
    throw std::logic_error("pose graph: no edge to remove");
  }
  edges_.pop_back();
}

void PoseGraph::pop_node() {
  if (poses_.empty()) {
    throw std::logic_error("pose graph: no node to remove");
  }
  const std::size_t last = poses_.size() - 1;
  if (std::any_of(edges_.begin(), edges_.end(),
                  [&](const PoseGraphEdge& e) { return e.from == last || e.to == last; })) {
    throw std::logic_error("pose graph: node " + std::to_string(last) + " still has edges");
  }
  poses_.pop_back();
  fixed_.pop_back();
}

double PoseGraph::edge_chi2(std::size_t edge) const {
  const PoseGraphEdge& e = edges_.at(edge);
  const core::Pose& Ti = poses_[e.from];
  const core::Pose& Tj = poses_[e.to];
  const Vec6 error = relative_pose_error<double>(Ti.t, to_eigen(Ti.q), Tj.t, to_eigen(Tj.q),
                                                 e.T_from_to.t, to_eigen(e.T_from_to.q));
  return error.dot(e.information * error);
}

PoseGraphSummary PoseGraph::optimize(const PoseGraphConfig& config) {
  require_config(config.loop_loss_scale > 0.0, "loop.graph.loop_loss_scale", "> 0",
                 config.loop_loss_scale);
  require_config(config.max_iterations > 0, "loop.graph.max_iterations", "> 0",
                 config.max_iterations);
  PoseGraphSummary summary;
  if (edges_.empty()) {
    summary.usable = true;
    return summary;
  }
  const auto t0 = core::now();
  // Parameter blocks: t (3) and q (4, Eigen's x, y, z, w order) per node.
  std::vector<Vec3> t(poses_.size());
  std::vector<Eigen::Quaterniond> q(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    t[i] = poses_[i].t;
    q[i] = to_eigen(core::quat_normalize(poses_[i].q));
  }
  ceres::Problem problem;
  ceres::Manifold* quaternion_manifold = new ceres::EigenQuaternionManifold;  // problem owns it
  for (const PoseGraphEdge& e : edges_) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4>(
        new RelativePoseCost{e.T_from_to.t, to_eigen(core::quat_normalize(e.T_from_to.q)),
                             sqrt_information_transposed(e.information)});
    ceres::LossFunction* loss = e.kind == EdgeKind::loop && e.robust
                                    ? make_loss(config.loop_loss, config.loop_loss_scale)
                                    : nullptr;
    problem.AddResidualBlock(cost, loss, t[e.from].data(), q[e.from].coeffs().data(),
                             t[e.to].data(), q[e.to].coeffs().data());
  }
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (!problem.HasParameterBlock(t[i].data())) {
      continue;  // a node without edges stays where it is
    }
    problem.SetManifold(q[i].coeffs().data(), quaternion_manifold);
    if (fixed_[i]) {
      problem.SetParameterBlockConstant(t[i].data());
      problem.SetParameterBlockConstant(q[i].coeffs().data());
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config.max_iterations;
  options.function_tolerance = config.function_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(options, &problem, &ceres_summary);

  summary.usable = ceres_summary.IsSolutionUsable();
  summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  if (summary.usable) {
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      poses_[i] = core::Pose{t[i], from_eigen(q[i])};
    }
  }
  summary.solve_ms = core::ms_since(t0);
  return summary;
}

Mat6 information_from_covariance(const Mat6& covariance) {
  if (!symmetric_positive_definite(covariance)) {
    throw InputError("pose graph: covariance not symmetric positive definite");
  }
  const Eigen::LLT<Mat6> llt(0.5 * (covariance + covariance.transpose()));
  Mat6 information = llt.solve(Mat6::Identity());
  return 0.5 * (information + information.transpose());
}

}  // namespace ekfslam::loop
