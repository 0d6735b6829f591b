#pragma once
// The pose graph in g2o's text format (docs/formats.md), which g2o, Ceres's pose_graph_3d
// example, GTSAM's readG2o and most SLAM tools read:
//   VERTEX_SE3:QUAT id x y z qx qy qz qw
//   EDGE_SE3:QUAT from to x y z qx qy qz qw  I11 I12 … I16 I22 … I66   (upper triangle)
//   FIX id
// g2o's EDGE_SE3:QUAT information is over [δt; vec(δq)] with δq = exp(δθ) ≈ [1, δθ/2],
// so it is D Ω D with D = diag(I, 2 I) of ours over [δt; δθ]; the reader maps it back.
// Loop edges are not marked in the format: the reader takes an edge between non-consecutive
// nodes (|from − to| ≠ 1) for a loop edge.

#include <iosfwd>
#include <string>

#include "ekfslam/loop/pose_graph.hpp"

namespace ekfslam::loop {

void write_g2o(std::ostream& out, const PoseGraph& graph);
void write_g2o_file(const std::string& path, const PoseGraph& graph);

/// Vertices must be numbered 0 … n−1 (in any order); unknown line types are skipped.
/// Throws InputError for a malformed line.
PoseGraph parse_g2o(const std::string& text);
PoseGraph read_g2o_file(const std::string& path);

}  // namespace ekfslam::loop
