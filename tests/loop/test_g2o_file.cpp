// The pose graph in g2o's text format (loop/g2o_file.hpp): written and read back unchanged,
// the information scaled to g2o's quaternion coordinates, malformed input rejected.

#include "ekfslam/loop/g2o_file.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "ekfslam/core/error.hpp"
#include "loop/pose_graph_scenes.hpp"

namespace ekfslam::loop {
namespace {

TEST(G2oFile, RoundTripKeepsPosesEdgesAndInformation) {
  core::RandomSource rng(21);
  test::CircleGraph scene = test::circle_graph(12, 2.0, 0.02, 0.01, rng);
  Mat6 dense = Mat6::Identity() * 50.0;
  dense(0, 4) = dense(4, 0) = 3.0;
  scene.graph.add_edge({11, 0, scene.truth[0], dense, EdgeKind::loop});
  std::ostringstream out;
  write_g2o(out, scene.graph);
  const PoseGraph read = parse_g2o(out.str());
  ASSERT_EQ(read.node_count(), scene.graph.node_count());
  ASSERT_EQ(read.edges().size(), scene.graph.edges().size());
  for (std::size_t i = 0; i < read.node_count(); ++i) {
    EXPECT_LT((read.pose(i).t - scene.graph.pose(i).t).norm(), 1e-12);
    EXPECT_LT((read.pose(i).q - scene.graph.pose(i).q).norm(), 1e-12);
  }
  for (std::size_t k = 0; k < read.edges().size(); ++k) {
    const PoseGraphEdge& a = read.edges()[k];
    const PoseGraphEdge& b = scene.graph.edges()[k];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_LT((a.information - b.information).norm(), 1e-9 * b.information.norm());
  }
}

TEST(G2oFile, WritesG2osLinesWithTheInformationOverTheQuaternionVector) {
  PoseGraph graph;
  graph.add_node({});
  graph.add_node({Vec3(1.0, 2.0, 3.0), core::quat_identity()});
  graph.add_edge(
      {0, 1, {Vec3(1.0, 2.0, 3.0), core::quat_identity()}, Mat6::Identity(), EdgeKind::odometry});
  std::ostringstream out;
  write_g2o(out, graph);
  const std::string text = out.str();
  EXPECT_NE(text.find("VERTEX_SE3:QUAT 1 1 2 3 0 0 0 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("FIX 0\n"), std::string::npos);
  // Ω over [δt; δθ] = I → over [δt; vec δq] = diag(1, 1, 1, 4, 4, 4).
  EXPECT_NE(
      text.find("EDGE_SE3:QUAT 0 1 1 2 3 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 4 0 4\n"),
      std::string::npos)
      << text;
}

TEST(G2oFile, RejectsMalformedInput) {
  EXPECT_THROW(parse_g2o("VERTEX_SE3:QUAT 0 1 2\n"), InputError);
  EXPECT_THROW(parse_g2o("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 2 0 0 0 0 0 0 1\n"),
               InputError);
  EXPECT_THROW(
      parse_g2o("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"),
      InputError);  // unknown vertex 1
  EXPECT_NO_THROW(parse_g2o("# a comment line\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"));
}

}  // namespace
}  // namespace ekfslam::loop
