#pragma once
// Synthetic pose graphs with known truth for the tests of loop/: a closed circle of poses,
// noisy odometry edges between consecutive poses, the dead-reckoned initial estimate.

#include <cmath>
#include <numbers>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/loop/pose_graph.hpp"

namespace ekfslam::test {

/// The measurement of the true relative pose T_i_j with noise [δt; δθ] ~ N(0, diag(σ_t², σ_r²)):
/// t = t_ij + δt, q = q_ij ⊗ exp(δθ).
inline core::Pose noisy_relative_pose(const core::Pose& T_i_j, double sigma_t, double sigma_r,
                                      core::RandomSource& rng) {
  return {T_i_j.t + rng.normal_vec3(sigma_t),
          core::quat_multiply(T_i_j.q, core::quat_from_rotation_vector(rng.normal_vec3(sigma_r)))};
}

inline Mat6 diagonal_information(double sigma_t, double sigma_r) {
  Mat6 information = Mat6::Zero();
  information.diagonal() << Vec3::Constant(1.0 / (sigma_t * sigma_t)),
      Vec3::Constant(1.0 / (sigma_r * sigma_r));
  return information;
}

struct CircleGraph {
  std::vector<core::Pose> truth;  ///< T_world_node
  loop::PoseGraph graph;          ///< odometry edges, initial = dead reckoning (node 0 true)
};

/// `n` poses on a circle of radius `radius` in the X–Z plane (the camera turns about its
/// y axis, pointing along the tangent), the last one step before the first.
inline CircleGraph circle_graph(std::size_t n, double radius, double sigma_t, double sigma_r,
                                core::RandomSource& rng) {
  CircleGraph scene;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    scene.truth.push_back(
        {Vec3(radius * std::sin(a), 0.1 * std::sin(3.0 * a), -radius * std::cos(a)),
         core::quat_from_rotation_vector(Vec3(0.0, -a, 0.0))});
  }
  core::Pose dead_reckoned = scene.truth.front();
  scene.graph.add_node(dead_reckoned);
  for (std::size_t i = 1; i < n; ++i) {
    const core::Pose T_i_j = core::compose(core::inverse(scene.truth[i - 1]), scene.truth[i]);
    const core::Pose measured = noisy_relative_pose(T_i_j, sigma_t, sigma_r, rng);
    dead_reckoned = core::compose(dead_reckoned, measured);
    scene.graph.add_node(dead_reckoned);
    scene.graph.add_edge(
        {i - 1, i, measured, diagonal_information(sigma_t, sigma_r), loop::EdgeKind::odometry});
  }
  return scene;
}

/// RMS position error of the graph's poses against the truth [m].
inline double position_rmse(const loop::PoseGraph& graph, const std::vector<core::Pose>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (graph.pose(i).t - truth[i].t).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

}  // namespace ekfslam::test
