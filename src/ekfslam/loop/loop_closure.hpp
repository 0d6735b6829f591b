#pragma once
// Loop closure over keyframes (docs/loop_closure.md). The pose graph's nodes are the
// keyframes, its odometry edges the online relative poses of consecutive keyframes with the
// covariance of the increment (process_link.hpp). A new keyframe is compared with the
// earlier ones at least min_keyframe_separation before it that are (1) reachable: the
// predicted offset within the chain's covariance (a χ² gate, widened by the distance from
// which a place can be seen), the max_candidates most reachable of them, (2) alike: mutual
// nearest descriptor matches of their keypoints, and (3) verified: 3-D 3-point RANSAC
// (frontend/rigid_ransac.hpp) on the matched points in the two camera frames, with enough
// inliers and a loop constraint whose NIS against the graph's prediction passes χ²₆. An
// accepted loop is a loop edge (robust loss); the graph is solved when the loop disagrees
// with it beyond the loop's own noise. A revisit (a loop to an earlier keyframe within the
// keyframe spacing) gets no node of its own: it becomes a pose on the earlier keyframe's node
// (LoopClosureConfig::merge_revisits), so the graph grows with the places, not the laps; and
// once the next keyframe is linked, nothing of it is kept (docs/loop_closure.md, "Bounded
// memory").

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/loop/chain_covariance.hpp"
#include "ekfslam/loop/keyframe.hpp"
#include "ekfslam/loop/loop_config.hpp"
#include "ekfslam/loop/pose_graph.hpp"
#include "ekfslam/loop/process_link.hpp"

namespace ekfslam::loop {

/// What became of a loop candidate.
enum class CandidateOutcome {
  accepted,
  too_few_matches,
  ransac,           ///< RANSAC found no transform
  too_few_inliers,  ///< fewer than RansacConfig::min_inliers or min_inlier_ratio
  no_covariance,    ///< the bootstrap failed
  nis,              ///< the loop disagrees with the graph's prediction
};
/// "accepted", "too_few_matches", "ransac", "too_few_inliers", "no_covariance", "nis".
const char* to_string(CandidateOutcome outcome);

/// One candidate pair and what became of it (a line of loops.jsonl).
struct LoopCandidate {
  std::size_t earlier = 0;  ///< keyframe ids (in the order they were added)
  std::size_t later = 0;
  std::size_t earlier_step = 0;  ///< their steps in the run
  std::size_t later_step = 0;
  double reach_d2 = 0.0;
  std::size_t matches = 0;
  std::size_t inliers = 0;
  double inlier_rms_m = 0.0;
  double nis = 0.0;
  /// eᵀ Σ_loop⁻¹ e: the graph's prediction against the loop's own covariance (when verified;
  /// LoopClosureConfig::solve_probability).
  double graph_nis = 0.0;
  CandidateOutcome outcome = CandidateOutcome::too_few_matches;
  core::Pose T_earlier_later;  ///< the verified relative pose of the cameras (when verified)
  bool accepted() const { return outcome == CandidateOutcome::accepted; }
};

class LoopClosure {
 public:
  LoopClosure(const LoopClosureConfig& config, std::uint64_t seed);

  /// Adds a keyframe (its id is set to keyframe_count() before it) linked to the previous one by
  /// their online relative pose with covariance `C_previous` over [δt (previous frame); δθ]
  /// (ignored for the first keyframe: node 0, fixed; replaced by 1 m² / 1 rad² when not
  /// positive definite), tests it against the earlier keyframes, merges it into the earlier
  /// keyframe's node when it is a revisit and solves the graph when a loop disagrees with it.
  /// Returns every candidate examined (the max_candidates most reachable).
  std::vector<LoopCandidate> add_keyframe(Keyframe keyframe, const Mat6& C_previous);

  /// T_world_corrected = correction() ∘ T_world_online after the last keyframe: its
  /// optimized pose ∘ the inverse of its online pose (identity before any loop).
  core::Pose correction() const;

  const LoopClosureConfig& config() const { return config_; }
  /// Keyframes added so far.
  std::size_t keyframe_count() const { return keyframe_count_; }
  /// The keyframes kept, by increasing id: every one on a node of its own, and the newest
  /// (a merged keyframe is dropped when the next one is added).
  const std::deque<Keyframe>& kept_keyframes() const { return keyframes_; }
  /// The newest keyframe (std::logic_error before the first).
  const Keyframe& newest_keyframe() const;
  /// The graph node the newest keyframe is a pose on — its own, or an earlier keyframe's when
  /// it was merged into it (LoopClosureConfig::merge_revisits) — and its pose relative to that
  /// node (the identity on its own node). Neither changes once the keyframe is added, so the
  /// steps after it can be recorded relative to that node. std::logic_error before the first.
  std::size_t newest_node() const;
  core::Pose newest_offset() const;
  /// Kept keyframe `keyframe`'s pose in `graph` (graph() or final_graph()): its node's pose,
  /// ∘ its offset from that node when it was merged. std::out_of_range for an id not kept.
  core::Pose keyframe_pose(std::size_t keyframe, const PoseGraph& graph) const;
  /// The graph as the online estimate uses it (loops that agreed with it within their noise
  /// wait for the next solve, LoopClosureConfig::solve_probability).
  const PoseGraph& graph() const { return graph_; }
  /// Whether loop edges wait for a solve.
  bool has_waiting_loops() const;
  /// The graph with the waiting loops solved too, for the trajectory after the run: graph()
  /// itself when none wait, else a solved copy, kept until the next keyframe (so the run's
  /// outputs, its map and the benchmark share one solve).
  [[nodiscard]] const PoseGraph& final_graph() const;
  std::size_t accepted_loops() const { return accepted_; }
  const std::vector<PoseGraphSummary>& optimizations() const { return optimizations_; }
  /// Bytes of the kept keyframes (Keyframe::memory_bytes, summed, after the releases).
  std::size_t keyframe_bytes() const { return keyframe_bytes_; }
  /// Earlier keyframes that passed the reachability gate, over all keyframes (at most
  /// max_candidates of each keyframe's were tested).
  std::size_t reachable_pairs() const { return reachable_; }
  /// Keyframes that released their keypoints at a revisit (LoopClosureConfig::release_revisits).
  std::size_t released_keyframes() const { return released_; }
  /// Keyframes merged into an earlier one's node (LoopClosureConfig::merge_revisits).
  std::size_t merged_keyframes() const { return merged_; }

 private:
  struct Reachable {
    std::size_t earlier = 0;
    double d2 = 0.0;
    double angle_rad = 0.0;
    Mat6 C_chain;
  };
  /// Where a keyframe is in the graph: on its own node (offset the identity, exact), or merged
  /// into an earlier keyframe's node at the loop's relative pose (its covariance is only
  /// needed for the next keyframe's edge: newest_offset_covariance_).
  struct Placement {
    std::size_t node = 0;
    core::Pose offset;
    bool merged = false;
  };
  /// Keeps `keyframe`'s mark on the chain (its last pose) when it keeps its keypoints, so
  /// that later keyframes test it.
  void mark_if_candidate(const Keyframe& keyframe);
  /// The earlier keyframes that pass the reachability gate, most reachable first.
  std::vector<Reachable> reachable_keyframes();
  /// Tests a candidate; when it is accepted, adds its loop edge and sets C_loop to its
  /// covariance.
  LoopCandidate test_candidate(const Reachable& r, Mat6& C_loop);
  /// Solves the graph, the edges from unsolved_edges_from_ on taken as new.
  void optimize();
  /// When the newest keyframe's only accepted loop (of `candidates`, covariance C_loop)
  /// shows it at an earlier keyframe's place: releases its keypoints
  /// (LoopClosureConfig::release_revisits) and merges it into that keyframe's node
  /// (merge_revisits). `in` is the edge into its node.
  void handle_revisit(const std::vector<LoopCandidate>& candidates, const RelativePose& in,
                      std::size_t in_from, const Mat6& C_loop);
  /// Replaces the newest keyframe's node, whose edges are `in` (from node `from`) and the
  /// accepted loop `c`, by a pose on the earlier keyframe's node; `in` composed with the loop
  /// becomes an edge into that node (fused with an earlier such edge between the same nodes).
  void merge_newest(const LoopCandidate& c, const RelativePose& in, std::size_t from,
                    const Mat6& C_loop);
  /// Where kept keyframe `id` is in keyframes_ (std::out_of_range when it is not kept).
  std::size_t index_of(std::size_t id) const;

  LoopClosureConfig config_;
  core::RandomSource rng_;
  PoseGraph graph_;
  std::deque<Keyframe> keyframes_;    ///< the kept keyframes, by increasing id
  std::deque<Placement> placements_;  ///< placements_[i]: keyframes_[i]'s
  std::size_t keyframe_count_ = 0;
  /// The online chain of keyframes (their odometry links), for the reachability gate.
  ChainCovariance chain_;
  /// The keyframes that keep their keypoints (the only candidates), by id, with their marks
  /// on chain_.
  std::deque<std::pair<std::size_t, ChainCovariance::Mark>> candidate_marks_;
  /// The covariance of the newest keyframe's offset from its node (zero on its own node).
  Mat6 newest_offset_covariance_ = Mat6::Zero();
  /// The edges made by merges, by their (from, to) nodes: where the next such edge is fused.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> merged_edges_;
  std::size_t merged_ = 0;
  bool fused_since_solve_ = false;  ///< an edge was fused since the last solve
  std::size_t accepted_ = 0;
  std::vector<PoseGraphSummary> optimizations_;
  std::size_t keyframe_bytes_ = 0;
  std::size_t reachable_ = 0;
  std::size_t released_ = 0;
  double reach_gate_ = 0.0;
  double nis_gate_ = 0.0;
  double solve_gate_ = 0.0;
  std::size_t unsolved_edges_from_ = 0;           ///< the first edge no solve has seen yet
  mutable std::optional<PoseGraph> final_graph_;  ///< final_graph()'s copy, when loops wait
};

}  // namespace ekfslam::loop
