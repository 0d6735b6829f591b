// The pose graph (loop/pose_graph.hpp) on synthetic circles with known truth: a loop edge
// removes the dead-reckoning drift, and a wrong loop edge is down-weighted by the robust loss.

#include "ekfslam/loop/pose_graph.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "loop/pose_graph_scenes.hpp"

namespace ekfslam::loop {
namespace {

constexpr double kSigmaT = 0.02;  // m per step
constexpr double kSigmaR = 0.01;  // rad per step

PoseGraphEdge true_loop_edge(const test::CircleGraph& scene, std::size_t from, std::size_t to,
                             core::RandomSource& rng) {
  const core::Pose T = core::compose(core::inverse(scene.truth[from]), scene.truth[to]);
  return {from, to, test::noisy_relative_pose(T, 0.01, 0.005, rng),
          test::diagonal_information(0.01, 0.005), EdgeKind::loop};
}

TEST(PoseGraph, WithoutLoopsTheOptimumIsTheDeadReckoning) {
  core::RandomSource rng(11);
  test::CircleGraph scene = test::circle_graph(30, 3.0, kSigmaT, kSigmaR, rng);
  const std::vector<core::Pose> before = [&] {
    std::vector<core::Pose> poses;
    for (std::size_t i = 0; i < scene.graph.node_count(); ++i) {
      poses.push_back(scene.graph.pose(i));
    }
    return poses;
  }();
  const PoseGraphSummary summary = scene.graph.optimize({});
  ASSERT_TRUE(summary.usable);
  EXPECT_LT(summary.final_cost, 1e-12);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_LT((scene.graph.pose(i).t - before[i].t).norm(), 1e-6) << "node " << i;
  }
}

TEST(PoseGraph, ALoopEdgeClosesTheGapAndReducesTheError) {
  // One loop over a random walk: the end-to-start gap closes to the loop edge's noise, and
  // the error along the loop drops to that of a bridge (in expectation about √3 below the
  // walk's for translation noise alone; more with the rotation's lever).
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    core::RandomSource rng(seed);
    test::CircleGraph scene = test::circle_graph(60, 3.0, kSigmaT, kSigmaR, rng);
    const double dead_reckoned = test::position_rmse(scene.graph, scene.truth);
    const auto gap = [&] {
      const core::Pose T = core::compose(core::inverse(scene.graph.pose(59)), scene.graph.pose(0));
      const core::Pose T_true = core::compose(core::inverse(scene.truth[59]), scene.truth[0]);
      return (T.t - T_true.t).norm();
    };
    const double gap_before = gap();
    scene.graph.add_edge(true_loop_edge(scene, 59, 0, rng));
    const PoseGraphSummary summary = scene.graph.optimize({});
    ASSERT_TRUE(summary.usable);
    const double optimized = test::position_rmse(scene.graph, scene.truth);
    EXPECT_LT(optimized, dead_reckoned / 1.5)
        << "seed " << seed << ": " << dead_reckoned << " -> " << optimized << " m";
    EXPECT_LT(gap(), 0.05) << "seed " << seed << ": gap " << gap_before << " -> " << gap();
    EXPECT_GT(gap_before, 0.1) << "seed " << seed;
    // The accepted loop is consistent with the optimized graph.
    EXPECT_LT(scene.graph.edge_chi2(scene.graph.edges().size() - 1),
              core::chi_square_quantile(0.999, 6.0));
    EXPECT_LT(summary.final_cost, summary.initial_cost);
  }
}

// A wrong loop: node 30 (the far side of the circle) claimed to be 0.2 m from node 0. With
// the robust loss the damage stays within a stated bound of the graph with only the
// correct loop; without it the graph is pulled apart.
TEST(PoseGraph, AWrongLoopEdgeIsDownWeightedByTheRobustLoss) {
  for (const std::uint64_t seed : {4u, 5u, 6u}) {
    core::RandomSource rng(seed);
    const test::CircleGraph scene = test::circle_graph(60, 3.0, kSigmaT, kSigmaR, rng);
    const PoseGraphEdge correct = true_loop_edge(scene, 59, 0, rng);
    PoseGraphEdge wrong = true_loop_edge(scene, 30, 0, rng);
    wrong.T_from_to = {Vec3(0.2, 0.0, 0.0), core::quat_identity()};

    test::CircleGraph reference = scene;
    reference.graph.add_edge(correct);
    ASSERT_TRUE(reference.graph.optimize({}).usable);
    const double reference_error = test::position_rmse(reference.graph, scene.truth);

    test::CircleGraph robust = scene;
    robust.graph.add_edge(correct);
    robust.graph.add_edge(wrong);
    ASSERT_TRUE(robust.graph.optimize({}).usable);
    const double robust_error = test::position_rmse(robust.graph, scene.truth);

    test::CircleGraph plain = scene;
    plain.graph.add_edge(correct);
    plain.graph.add_edge(wrong);
    PoseGraphConfig no_loss;
    no_loss.loop_loss = RobustLoss::none;
    ASSERT_TRUE(plain.graph.optimize(no_loss).usable);
    const double plain_error = test::position_rmse(plain.graph, scene.truth);

    // The stated bound: at most 5 cm more RMS error than without the wrong loop.
    EXPECT_LT(robust_error, reference_error + 0.05)
        << "seed " << seed << ": reference " << reference_error << ", robust " << robust_error;
    EXPECT_GT(plain_error, 10.0 * robust_error) << "seed " << seed << ": plain " << plain_error;
    // And the wrong edge stays visibly inconsistent with the optimized graph.
    EXPECT_GT(robust.graph.edge_chi2(robust.graph.edges().size() - 1),
              core::chi_square_quantile(0.999, 6.0));
  }
}

TEST(PoseGraph, RejectsBadEdges) {
  PoseGraph graph;
  graph.add_node({});
  graph.add_node({});
  EXPECT_THROW(graph.add_edge({0, 2, {}, Mat6::Identity(), EdgeKind::odometry}), InputError);
  EXPECT_THROW(graph.add_edge({0, 0, {}, Mat6::Identity(), EdgeKind::odometry}), InputError);
  Mat6 not_pd = Mat6::Identity();
  not_pd(3, 3) = -1.0;
  EXPECT_THROW(graph.add_edge({0, 1, {}, not_pd, EdgeKind::odometry}), InputError);
  EXPECT_NO_THROW(graph.add_edge({0, 1, {}, Mat6::Identity(), EdgeKind::odometry}));
  EXPECT_THROW(information_from_covariance(not_pd), InputError);
}

TEST(PoseGraph, PopsItsLastEdgesAndNodesAndReplacesAMeasurement) {
  PoseGraph graph;
  EXPECT_THROW(graph.pop_node(), std::logic_error);
  EXPECT_THROW(graph.pop_edge(), std::logic_error);
  graph.add_node({});
  graph.add_node({Vec3(1, 0, 0), core::quat_identity()});
  graph.add_node({Vec3(2, 0, 0), core::quat_identity()});
  graph.add_edge({0, 1, {Vec3(1, 0, 0), core::quat_identity()}, Mat6::Identity()});
  graph.add_edge({1, 2, {Vec3(1, 0, 0), core::quat_identity()}, Mat6::Identity()});
  EXPECT_THROW(graph.pop_node(), std::logic_error);  // node 2 still has an edge
  graph.pop_edge();
  graph.pop_node();
  EXPECT_EQ(graph.node_count(), 2u);
  ASSERT_EQ(graph.edges().size(), 1u);
  EXPECT_EQ(graph.edges()[0].to, 1u);
  const core::Pose T{Vec3(0.5, 0, 0), core::quat_identity()};
  graph.set_edge_measurement(0, T, 4.0 * Mat6::Identity());
  EXPECT_EQ(graph.edges()[0].T_from_to.t, T.t);
  EXPECT_EQ(graph.edges()[0].information, 4.0 * Mat6::Identity());
  EXPECT_THROW(graph.set_edge_measurement(0, T, -Mat6::Identity()), InputError);
  EXPECT_THROW(graph.set_edge_measurement(1, T, Mat6::Identity()), std::out_of_range);
  ASSERT_TRUE(graph.optimize({}).usable);
  EXPECT_LT((graph.pose(1).t - T.t).norm(), 1e-6);  // the new measurement holds
}

TEST(PoseGraph, InformationIsTheInverseCovariance) {
  Mat6 A;
  core::RandomSource rng(9);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      A(r, c) = rng.normal();
    }
  }
  const Mat6 covariance = A * A.transpose() + 0.1 * Mat6::Identity();
  EXPECT_LT((information_from_covariance(covariance) * covariance - Mat6::Identity()).norm(), 1e-9);
}

}  // namespace
}  // namespace ekfslam::loop
