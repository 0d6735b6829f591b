// Loop closure over keyframes (loop/loop_closure.hpp) on synthetic keyframes with known
// truth: a closed loop found and its drift removed, a second lap that keeps one keyframe per
// place, two identical rooms that must not be taken for one, and the correction's covariance
// against its Jacobian.

#include "ekfslam/loop/loop_closure.hpp"

#include <gtest/gtest.h>

#include <map>
#include <numbers>
#include <set>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/loop/loop_closing_estimator.hpp"
#include "loop/keyframe_scenes.hpp"
#include "support/numerical_jacobian.hpp"
#include "support/random_pose.hpp"

namespace ekfslam::loop {
namespace {

TEST(LoopClosure, CorrectedPoseCovarianceIsTheCorrectionsJacobian) {
  core::RandomSource rng(47);
  const core::Pose T_c = test::random_pose(rng, 2.0, 1.0);
  const core::Pose T = test::random_pose(rng, 2.0, 1.0);
  const auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    const core::Pose out = core::compose(T_c, core::Pose{x.head<3>(), Quat(x.tail<4>())});
    Eigen::VectorXd y(7);
    y << out.t, core::quat_multiply(T_c.q, Quat(x.tail<4>()));  // unnormalized, as J is
    return y;
  };
  Eigen::VectorXd x(7);
  x << T.t, T.q;
  const Eigen::MatrixXd J = test::numerical_jacobian(f, x);
  const Mat7 P = test::random_pose_covariance(rng);
  EXPECT_LT((corrected_pose_covariance(T_c, P) - J * P * J.transpose()).norm(), 1e-6);
}

std::vector<core::Pose> circle_anchors(std::size_t n, double radius) {
  std::vector<core::Pose> anchors;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    anchors.push_back({Vec3(radius * std::sin(a), 0.0, -radius * std::cos(a)),
                       core::quat_from_rotation_vector(Vec3(0.0, -a, 0.0))});
  }
  anchors.push_back(anchors.front());  // the robot returns to where it started
  return anchors;
}

/// Where a keyframe was placed when it was added (it never moves: a merged keyframe is dropped
/// once the next is linked, so a run keeps this, as ekf-fr-lc's step records do).
struct Placed {
  std::size_t node = 0;
  core::Pose offset;
  bool appearance = false;  ///< whether it kept its keypoints
  std::size_t nodes = 0;    ///< the graph's nodes and edges after it
  std::size_t edges = 0;
};

struct LoopRun {
  LoopClosure loop;
  std::vector<LoopCandidate> candidates;
  std::vector<Placed> placed;  ///< per keyframe
  /// Every keyframe's pose in `graph` (the run's graph() or final_graph()).
  std::vector<core::Pose> poses(const PoseGraph& graph) const {
    std::vector<core::Pose> out;
    for (const Placed& p : placed) {
      out.push_back(core::compose(graph.pose(p.node), p.offset));
    }
    return out;
  }
};

LoopRun run_keyframes(const test::KeyframeSequence& s, const LoopClosureConfig& config = {}) {
  LoopRun run{LoopClosure(config, 1), {}, {}};
  for (const Keyframe& kf : s.keyframes) {
    const auto found = run.loop.add_keyframe(kf, s.link_covariance);
    run.candidates.insert(run.candidates.end(), found.begin(), found.end());
    run.placed.push_back({run.loop.newest_node(), run.loop.newest_offset(),
                          run.loop.newest_keyframe().has_appearance(),
                          run.loop.graph().node_count(), run.loop.graph().edges().size()});
  }
  return run;
}

double anchor_rmse(const std::vector<core::Pose>& estimate, const std::vector<core::Pose>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (estimate[i].t - truth[i].t).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

TEST(LoopClosure, AReturnToTheStartIsFoundVerifiedAndRemovesTheDrift) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    core::RandomSource rng(seed);
    const test::Landmarks landmarks =
        test::random_landmarks(600, Vec3(-7, -1, -7), Vec3(7, 1, 7), rng);
    const test::KeyframeSequence s =
        test::keyframe_sequence(circle_anchors(16, 5.0), landmarks, 0.05, 0.02, 3.0, rng);
    LoopRun run = run_keyframes(s);
    ASSERT_EQ(run.loop.keyframe_count(), s.true_poses.size());
    // The return to the start is a revisit: a pose on node 0, not a node of its own.
    EXPECT_EQ(run.loop.merged_keyframes(), 1u) << "seed " << seed;
    EXPECT_EQ(run.placed[16].node, 0u) << "seed " << seed;
    ASSERT_EQ(run.loop.graph().node_count(), s.true_poses.size() - run.loop.merged_keyframes());
    EXPECT_GT(run.loop.accepted_loops(), 0u) << "seed " << seed;
    bool closes_the_circle = false;
    std::map<std::size_t, std::size_t> per_keyframe;
    for (const LoopCandidate& c : run.candidates) {
      EXPECT_LE(++per_keyframe[c.later], LoopClosureConfig{}.max_candidates);
      EXPECT_GE(c.later, c.earlier + LoopClosureConfig{}.min_keyframe_separation);
      EXPECT_EQ(c.earlier_step, c.earlier);  // keyframe i is step i here
      if (!c.accepted()) {
        continue;
      }
      // No accepted loop that the truth contradicts.
      const core::Pose truth =
          core::compose(core::inverse(s.true_poses[c.earlier]), s.true_poses[c.later]);
      EXPECT_LT((c.T_earlier_later.t - truth.t).norm(), 0.05) << c.earlier << "-" << c.later;
      closes_the_circle = closes_the_circle || (c.later >= 14 && c.earlier <= 1);
      EXPECT_LT(c.nis, core::chi_square_quantile(0.999, 6.0));
      EXPECT_GE(c.inliers, 10u);
    }
    EXPECT_TRUE(closes_the_circle) << "seed " << seed;
    const std::vector<core::Pose> optimized = run.poses(run.loop.graph());
    std::vector<core::Pose> online;
    for (const Keyframe& kf : s.keyframes) {
      online.push_back(kf.T_world_cam);
    }
    const double before = anchor_rmse(online, s.true_poses);
    const double after = anchor_rmse(optimized, s.true_poses);
    // The keyframes that closed the loop land on their true places (the gap closes), and
    // the error along the loop drops.
    EXPECT_LT(after, before) << "seed " << seed << ": " << before << " -> " << after;
    EXPECT_LT((optimized[15].t - s.true_poses[15].t).norm(), 0.05) << "seed " << seed;
    EXPECT_GT((online[15].t - s.true_poses[15].t).norm(), 0.15) << "seed " << seed;
    // The online pose is corrected through the latest keyframe.
    const core::Pose corrected = core::compose(run.loop.correction(), online.back());
    EXPECT_LT((corrected.t - optimized.back().t).norm(), 1e-9);
  }
}

/// `n` laps of the 5 m circle (16 keyframes a lap, back at the start after the last): from
/// the second on every keyframe is at a place the first has; links with noise (σ_t, σ_r).
test::KeyframeSequence laps(std::size_t n, double sigma_t, double sigma_r, std::uint64_t seed) {
  std::vector<core::Pose> lap = circle_anchors(16, 5.0);
  lap.pop_back();
  std::vector<core::Pose> anchors;
  for (std::size_t i = 0; i < n; ++i) {
    anchors.insert(anchors.end(), lap.begin(), lap.end());
  }
  anchors.push_back(lap.front());
  core::RandomSource rng(seed);
  const test::Landmarks landmarks =
      test::random_landmarks(600, Vec3(-7, -1, -7), Vec3(7, 1, 7), rng);
  return test::keyframe_sequence(anchors, landmarks, sigma_t, sigma_r, 3.0, rng);
}

TEST(LoopClosure, ASecondLapKeepsOneKeyframePerPlaceAndStillClosesLoops) {
  const test::KeyframeSequence s = laps(2, 0.05, 0.02, 4);
  LoopClosureConfig keep_all;
  keep_all.release_revisits = false;
  const LoopRun all = run_keyframes(s, keep_all);
  const LoopRun released = run_keyframes(s);
  EXPECT_EQ(all.loop.released_keyframes(), 0u);
  // Every second-lap keyframe with an accepted loop to its twin released its keypoints...
  std::size_t revisits = 0;
  for (const LoopCandidate& c : released.candidates) {
    EXPECT_TRUE(released.placed[c.earlier].appearance)
        << "a released keyframe was a candidate: " << c.earlier;
    if (c.accepted() && !moved_enough(core::Pose{}, c.T_earlier_later, KeyframeConfig{}) &&
        !released.placed[c.later].appearance) {
      ++revisits;
    }
  }
  EXPECT_GE(released.loop.released_keyframes(), 8u);
  EXPECT_EQ(released.loop.released_keyframes(), revisits);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_TRUE(released.placed[i].appearance) << i;  // the first lap's stay
  }
  EXPECT_LT(released.loop.keyframe_bytes(), all.loop.keyframe_bytes());
  // ... and the loops still hold the second lap to the first.
  EXPECT_GE(released.loop.accepted_loops(), 8u);
  const std::size_t last = s.true_poses.size() - 1;
  EXPECT_LT(
      (released.loop.keyframe_pose(last, released.loop.graph()).t - s.true_poses[last].t).norm(),
      0.05);
}

TEST(LoopClosure, LapAfterLapTheGraphGrowsWithThePlacesNotTheLaps) {
  const test::KeyframeSequence s = laps(3, 0.05, 0.02, 6);
  LoopClosureConfig node_per_keyframe;
  node_per_keyframe.merge_revisits = false;
  const LoopRun all = run_keyframes(s, node_per_keyframe);
  const LoopRun merged = run_keyframes(s);
  std::vector<std::size_t> nodes, edges;  // after each keyframe
  for (const Placed& p : merged.placed) {
    nodes.push_back(p.nodes);
    edges.push_back(p.edges);
  }
  const LoopClosure& loop = merged.loop;
  ASSERT_EQ(loop.keyframe_count(), 49u);
  EXPECT_EQ(all.loop.graph().node_count(), 49u);
  EXPECT_EQ(all.loop.merged_keyframes(), 0u);
  // Every released revisit was merged (one loop per keyframe), into a first-lap node.
  EXPECT_EQ(loop.merged_keyframes(), loop.released_keyframes());
  EXPECT_EQ(loop.graph().node_count(), 49u - loop.merged_keyframes());
  std::size_t merges = 0;
  for (std::size_t k = 1; k < loop.keyframe_count(); ++k) {
    if (nodes[k] == nodes[k - 1]) {  // merged: no node of its own
      ++merges;
      EXPECT_FALSE(merged.placed[k].appearance) << k;
      EXPECT_LT(merged.placed[k].node, 16u) << k;
    } else {
      EXPECT_EQ(merged.placed[k].node, nodes[k] - 1) << k;
    }
  }
  EXPECT_EQ(merges, loop.merged_keyframes());
  // Only the keyframes on a node of their own are kept, and the newest.
  const bool newest_merged = nodes[48] == nodes[47];
  EXPECT_EQ(loop.kept_keyframes().size(), loop.graph().node_count() + (newest_merged ? 1u : 0u));
  for (std::size_t k = 1; k < 48; ++k) {
    if (nodes[k] == nodes[k - 1]) {
      EXPECT_THROW(static_cast<void>(loop.keyframe_pose(k, loop.graph())), std::out_of_range) << k;
    }
  }
  EXPECT_GE(merges, 24u);
  // The third lap adds (almost) nothing: its places have nodes, its edges are fused into the
  // second lap's.
  EXPECT_LE(nodes[48] - nodes[32], 2u);
  EXPECT_LE(edges[48] - edges[32], 4u);
  EXPECT_LE(nodes[48], 16u + 6u);
  // And the estimate is as good as with a node per keyframe (the links' noise leaves both
  // ~0.17 m off mid-lap): every keyframe, and the last at the start.
  const std::vector<core::Pose> with_merges = merged.poses(loop.final_graph());
  const std::vector<core::Pose> with_all = all.poses(all.loop.final_graph());
  const double rmse_merged = anchor_rmse(with_merges, s.true_poses);
  const double rmse_all = anchor_rmse(with_all, s.true_poses);
  EXPECT_LT(rmse_merged, 1.2 * rmse_all) << rmse_merged << " vs " << rmse_all;
  EXPECT_LT((with_merges.back().t - s.true_poses.back().t).norm(), 0.05);
}

TEST(LoopClosure, TheGraphIsSolvedOnlyWhenALoopDisagreesWithItBeyondTheLoopsNoise) {
  // Two laps, each link's noise (5 mm, 0.002 rad) below the loops' floors (1 cm, 0.005 rad):
  // the first closure disagrees with the chain's lap of drift, most of the second lap's loops
  // agree with the solved graph.
  const test::KeyframeSequence s = laps(2, 0.005, 0.002, 5);
  LoopClosureConfig always;
  always.solve_probability = 0.0;
  const LoopRun every = run_keyframes(s, always);
  const LoopRun gated = run_keyframes(s);
  std::set<std::size_t> with_loops;   // keyframes with an accepted loop
  std::set<std::size_t> disagreeing;  // ... one of them beyond the loop's own noise
  const double gate = core::chi_square_quantile(LoopClosureConfig{}.solve_probability, 6.0);
  for (const LoopCandidate& c : gated.candidates) {
    if (c.accepted()) {
      with_loops.insert(c.later);
      if (c.graph_nis >= gate) {
        disagreeing.insert(c.later);
      }
    }
  }
  EXPECT_EQ(every.loop.optimizations().size(), every.loop.accepted_loops() > 0 ? [&] {
    std::set<std::size_t> k;
    for (const LoopCandidate& c : every.candidates) {
      if (c.accepted()) {
        k.insert(c.later);
      }
    }
    return k.size();
  }() : 0u);
  EXPECT_EQ(gated.loop.optimizations().size(), disagreeing.size());
  EXPECT_LT(gated.loop.optimizations().size(), with_loops.size());  // solves were saved
  EXPECT_GE(gated.loop.optimizations().size(), 1u);
  // The skipped loops' edges are in the graph, and the result is as good.
  const std::size_t last = s.true_poses.size() - 1;
  EXPECT_LT((gated.loop.keyframe_pose(last, gated.loop.graph()).t - s.true_poses[last].t).norm(),
            0.05);
  EXPECT_LT((every.loop.keyframe_pose(last, every.loop.graph()).t - s.true_poses[last].t).norm(),
            0.05);
  // After the run the loops that waited are solved too; with none waiting that is the graph.
  EXPECT_FALSE(every.loop.has_waiting_loops());
  const PoseGraph& final_every = every.loop.final_graph();
  EXPECT_EQ(&final_every, &every.loop.graph());
  for (std::size_t i = 0; i < every.loop.graph().node_count(); ++i) {
    EXPECT_EQ(final_every.pose(i).t, every.loop.graph().pose(i).t) << i;
  }
  const PoseGraph& final_gated = gated.loop.final_graph();
  EXPECT_EQ(&gated.loop.final_graph(), &final_gated);  // solved once, kept
  ASSERT_EQ(final_gated.node_count(), gated.loop.graph().node_count());
  EXPECT_LT((gated.loop.keyframe_pose(last, final_gated).t - s.true_poses[last].t).norm(), 0.05);
  if (gated.loop.has_waiting_loops()) {
    const std::size_t n = gated.loop.graph().node_count() - 1;
    EXPECT_NE(final_gated.pose(n).t, gated.loop.graph().pose(n).t);
  }
}

TEST(LoopClosure, TwoIdenticalRoomsAreNotTakenForOne) {
  // Room B is room A moved 10 m along x, landmark for landmark, descriptor for descriptor;
  // the robot walks through A, then B. The keyframes in B look exactly like those in A.
  // With the reachability gate off (view radius 100 m) the pairs across the rooms are
  // matched and verified by RANSAC, and the NIS against the graph's prediction rejects them.
  for (const double view_radius_m : {1.5, 100.0}) {
    for (const double sigma_t : {0.05, 0.3}) {
      for (const std::uint64_t seed : {1u, 2u}) {
        core::RandomSource rng(seed);
        test::Landmarks room = test::random_landmarks(150, Vec3(-2, -1, 0), Vec3(2, 1, 4), rng);
        const std::size_t n = room.p_world.size();
        for (std::size_t k = 0; k < n; ++k) {
          room.p_world.push_back(room.p_world[k] + Vec3(10.0, 0.0, 0.0));
          room.descriptors.push_back(room.descriptors[k]);
        }
        std::vector<core::Pose> anchors;
        for (int i = 0; i <= 14; ++i) {
          anchors.push_back({Vec3(-1.0 + static_cast<double>(i), 0.0, 0.0), core::quat_identity()});
        }
        const test::KeyframeSequence s =
            test::keyframe_sequence(anchors, room, sigma_t, 0.01, 3.0, rng);
        LoopClosureConfig config;
        config.view_radius_m = view_radius_m;
        config.min_keyframe_separation = 2;
        config.max_candidates = 100;  // every reachable pair: the gate, not the cap, decides
        const LoopRun run = run_keyframes(s, config);
        std::size_t rejected_across = 0;
        for (const LoopCandidate& c : run.candidates) {
          const double true_offset = (s.true_poses[c.later].t - s.true_poses[c.earlier].t).norm();
          if (c.accepted()) {
            const core::Pose truth =
                core::compose(core::inverse(s.true_poses[c.earlier]), s.true_poses[c.later]);
            EXPECT_LT((c.T_earlier_later.t - truth.t).norm(), 0.1)
                << "false loop " << c.earlier << "-" << c.later << " (true offset " << true_offset
                << " m), sigma_t " << sigma_t << ", seed " << seed;
          }
          rejected_across += (true_offset > 6.0 && c.outcome == CandidateOutcome::nis) ? 1 : 0;
        }
        if (view_radius_m > 10.0) {
          EXPECT_GT(rejected_across, 0u) << "sigma_t " << sigma_t << ", seed " << seed;
        }
      }
    }
  }
}

}  // namespace
}  // namespace ekfslam::loop
