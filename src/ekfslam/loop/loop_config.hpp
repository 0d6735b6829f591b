#pragma once
// The configuration of loop closure (ekf-fr-lc, docs/loop_closure.md): plain data, part of
// every configuration whether loop closure is built or not (EKFSLAM_BUILD_LOOP), so that the
// config module reads and dumps the `loop:` keys without depending on Ceres, and every YAML
// file reads the same either way. LoopClosure (loop_closure.hpp) validates it again.

#include <cstddef>

#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/frontend/rigid_ransac.hpp"

namespace ekfslam::loop {

enum class RobustLoss { none, huber, cauchy };

struct PoseGraphConfig {
  /// The loss on loop edges (odometry edges are never robustified).
  RobustLoss loop_loss = RobustLoss::cauchy;
  /// Its scale a on the whitened error norm: the loss is quadratic up to ‖Lᵀe‖ ≈ a. The
  /// default √χ²₆(0.95) = 3.55 leaves a correct loop edge nearly its full weight.
  double loop_loss_scale = 3.55;
  int max_iterations = 100;
  /// Relative decrease of the cost that ends the solve (Ceres' default; 10⁻¹⁰ gave the same
  /// trajectories on every suite at up to 3× the solve time, docs/loop_closure.md).
  double function_tolerance = 1e-6;
};

struct KeyframeConfig {
  /// A new keyframe when the camera has moved this far from the last one...
  double translation_m = 0.1;
  /// ... or turned this much [rad] (10°: a quarter of the SR4000's 43° horizontal field).
  double rotation_rad = 0.1745;
  /// The keypoints kept, strongest detector response first (memory and matching time).
  std::size_t max_keypoints = 150;
};

struct LoopClosureConfig {
  PoseGraphConfig graph;
  KeyframeConfig keyframes;
  /// Candidates are at least this many keyframes before the new one: the nearer ones see
  /// what the odometry between them already matched.
  std::size_t min_keyframe_separation = 10;
  /// Of the reachable earlier keyframes, the ones with the smallest d² tested (brute force
  /// matching: the cost per keyframe is bounded), each at least candidate_spacing keyframes
  /// from those chosen before it: the most reachable are the neighbours of one another along
  /// the chain (one pass through a place), and the cap must not be spent on one pass.
  std::size_t max_candidates = 20;
  /// The candidates of a keyframe are tested, most reachable first, until this many loops are
  /// accepted: the loops of one keyframe share its keypoints' errors (they are not
  /// independent constraints), and in a place visited again and again each would add an edge
  /// to every earlier pass. 1 measured as accurate as 3 and unlimited, with the fewest loops
  /// the truth puts far off (docs/loop_closure.md, "Lap after lap").
  std::size_t max_loops_per_keyframe = 1;
  std::size_t candidate_spacing = 2;
  /// The reachability gate: χ²₃(reach_probability) on the predicted offset, its covariance
  /// the chain's plus view_radius_m² I (a place is seen from metres away).
  double reach_probability = 0.999;
  double view_radius_m = 1.5;
  /// And the predicted relative rotation below view_angle_rad plus 3 σ of the chain's
  /// rotation: two keyframes see the same place only when they look roughly the same way
  /// (the SR4000's field of view is 43° × 35°); keeps the max_candidates for those.
  double view_angle_rad = 0.7854;
  frontend::MatchConfig match;
  /// A keyframe needs this many keypoints, and a candidate this many descriptor matches.
  std::size_t min_matches = 10;
  frontend::RansacConfig ransac{0.03, 0.01, 0.99, 1000, 10};
  /// Also at least this fraction of the matches.
  double min_inlier_ratio = 0.6;
  /// The loop constraint's covariance: the bootstrap of its inliers, floored.
  frontend::BootstrapConfig bootstrap{50, 0.01, 0.005};
  /// The NIS of the loop against the graph's prediction must be below χ²₆(nis_probability).
  double nis_probability = 0.999;
  /// The graph is solved at a keyframe only when one of its accepted loops disagrees with
  /// the graph's prediction beyond the loop's own noise: eᵀ Σ_loop⁻¹ e ≥ χ²₆(solve_probability)
  /// (the loop's `graph_nis`). A loop the graph already meets within its noise would move the
  /// poses by less than that noise; its edge waits in the graph for the next solve. 0 solves
  /// at every accepted loop.
  double solve_probability = 0.95;
  /// The chain's covariance (both gates) is the edges' compounded times this: ekf-fr's pose
  /// covariance is overconfident (its median pose NEES on the simulated loops is 4.4–14.6
  /// where 5.3 is consistent: up to 2.8×), and a true loop must not fail the NIS gate for it.
  double chain_covariance_scale = 3.0;
  /// One keyframe per place (bounded memory): a new keyframe with an accepted loop to an
  /// earlier one it is not keyframes.translation_m / rotation_rad away from (by the verified
  /// relative pose: it would not have been made with that one as the last keyframe) releases
  /// its keypoints and stays a pose in the graph; later keyframes are compared with the
  /// earlier one. false keeps every keyframe's keypoints.
  bool release_revisits = true;
  /// One node per place (bounded cost): a released revisit is not a node of its own but a
  /// pose on the earlier keyframe's node, by the loop's verified relative pose; the edge
  /// into it, composed with the loop, links the previous keyframe's node to that node, and
  /// the next keyframe's edge starts from there (docs/loop_closure.md, "One node per
  /// place"). Composed edges between the same two nodes are fused into one. Acts on the
  /// revisits release_revisits releases (none when it is false). false: a node per keyframe.
  bool merge_revisits = true;
};

}  // namespace ekfslam::loop
