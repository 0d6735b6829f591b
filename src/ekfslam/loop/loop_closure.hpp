#pragma once
// Loop closure over ekf-fr's submaps (docs/loop_closure.md). The pose graph's nodes are the
// anchors of the filter processes (the running one last), its odometry edges the links of
// the resets. When a process ends, its submap is compared with every earlier one that is
// (1) reachable: the anchors' predicted offset within the chain's covariance (a χ²₃ gate,
// widened by the distance from which a place can be seen), (2) alike: mutual nearest
// descriptor matches of their features, and (3) verified: 3-D 3-point RANSAC
// (frontend/rigid_ransac.hpp) on the matched points in the two anchor frames, with enough
// inliers and a loop constraint whose NIS against the graph's prediction passes χ²₆. An
// accepted loop is a loop edge (robust loss), and the graph is optimized at once.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/frontend/rigid_ransac.hpp"
#include "ekfslam/loop/pose_graph.hpp"
#include "ekfslam/loop/submap.hpp"
#include "ekfslam/pipeline/filter_process.hpp"

namespace ekfslam::loop {

struct LoopClosureConfig {
  PoseGraphConfig graph;
  /// Candidates end at least this many submaps before the new one (its neighbours share
  /// its features through the link already).
  std::size_t min_submap_separation = 2;
  /// The reachability gate: χ²₃(reach_probability) on the anchors' predicted offset, its
  /// covariance the chain's plus view_radius_m² I (a place is seen from metres away).
  double reach_probability = 0.999;
  double view_radius_m = 1.5;
  frontend::MatchConfig match;
  std::size_t min_matches = 10;
  frontend::RansacConfig ransac{0.03, 0.01, 0.99, 1000, 10};
  /// Also at least this fraction of the matches.
  double min_inlier_ratio = 0.4;
  /// The loop constraint's covariance: the bootstrap of its inliers, floored.
  frontend::BootstrapConfig bootstrap{50, 0.01, 0.005};
  /// The NIS of the loop against the graph's prediction must be below χ²₆(nis_probability).
  double nis_probability = 0.999;
};

/// One candidate pair and what became of it (a line of loops.jsonl).
struct LoopCandidate {
  std::size_t earlier = 0;  ///< submap ids
  std::size_t later = 0;
  double reach_d2 = 0.0;
  std::size_t matches = 0;
  std::size_t inliers = 0;
  double inlier_rms_m = 0.0;
  double nis = 0.0;
  bool accepted = false;
  /// "accepted", or why not: "unreachable", "too_few_matches", "ransac", "too_few_inliers",
  /// "no_covariance", "nis".
  std::string reason;
  core::Pose T_earlier_later;  ///< the verified relative pose of the anchors (when verified)
};

class LoopClosure {
 public:
  LoopClosure(const LoopClosureConfig& config, std::uint64_t seed);

  /// The first process starts at `T_world_anchor` (node 0, fixed).
  void start(const core::Pose& T_world_anchor);

  /// The running process ended (`ended`, its keyframes) and the next one starts at
  /// `T_world_next_anchor`: the submap is stored, the next anchor added with the link, and
  /// the submap is tested against the earlier ones. Returns every candidate examined.
  std::vector<LoopCandidate> close_submap(const pipeline::FilterProcess& ended,
                                          const std::vector<WorldKeyframe>& keyframes,
                                          const core::Pose& T_world_next_anchor);

  /// T_world_corrected = correction() ∘ T_world_online for the running process: its
  /// anchor's optimized pose ∘ the inverse of its online pose.
  core::Pose correction() const;

  const std::vector<Submap>& submaps() const { return submaps_; }
  /// Node i is the anchor of process i (submap i; the running one is the last node).
  const PoseGraph& graph() const { return graph_; }
  std::size_t accepted_loops() const { return accepted_; }
  const std::vector<PoseGraphSummary>& optimizations() const { return optimizations_; }

 private:
  LoopCandidate test_candidate(const Submap& earlier, const Submap& later);
  /// The chain's covariance of T_earlier_later over the minimal coordinates, by
  /// compounding the link covariances (conservative after loops: it ignores them).
  Mat6 chain_covariance(std::size_t earlier, std::size_t later) const;

  LoopClosureConfig config_;
  core::RandomSource rng_;
  PoseGraph graph_;
  std::vector<core::Pose> online_anchors_;  ///< node i's pose as ekf-fr estimated it
  std::vector<Submap> submaps_;
  std::vector<SubmapLink> links_;  ///< links_[i]: node i → node i + 1
  std::size_t accepted_ = 0;
  std::vector<PoseGraphSummary> optimizations_;
  double reach_gate_ = 0.0;
  double nis_gate_ = 0.0;
};

/// First-order covariance of T_a_c = T_a_b ∘ T_b_c over the minimal coordinates
/// [δt (frame a); δθ], from independent covariances of T_a_b and T_b_c.
Mat6 compound_covariance(const core::Pose& T_a_b, const Mat6& C_ab, const core::Pose& T_b_c,
                         const Mat6& C_bc);

}  // namespace ekfslam::loop
