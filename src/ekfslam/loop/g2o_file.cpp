#include "ekfslam/loop/g2o_file.hpp"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::loop {
namespace {

/// D = diag(I, 2 I): [δt; δθ] = D [δt; vec(δq)].
Mat6 g2o_scaling() {
  Mat6 D = Mat6::Identity();
  D.bottomRightCorner<3, 3>() *= 2.0;
  return D;
}

void write_pose(std::ostream& out, const core::Pose& T) {
  const Quat q = core::quat_normalize(T.q);
  out << T.t.x() << ' ' << T.t.y() << ' ' << T.t.z() << ' ' << q[1] << ' ' << q[2] << ' ' << q[3]
      << ' ' << q[0];
}

core::Pose read_pose(std::istringstream& in, const std::string& line) {
  double x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 0;
  if (!(in >> x >> y >> z >> qx >> qy >> qz >> qw)) {
    throw InputError("g2o: malformed pose in line '" + line + "'");
  }
  const Quat q(qw, qx, qy, qz);
  if (!(q.norm() > 0.5 && q.norm() < 2.0)) {
    throw InputError("g2o: not a unit quaternion in line '" + line + "'");
  }
  return core::Pose{Vec3(x, y, z), core::quat_normalize(q)};
}

}  // namespace

void write_g2o(std::ostream& out, const PoseGraph& graph) {
  out << std::setprecision(17);
  for (std::size_t i = 0; i < graph.node_count(); ++i) {
    out << "VERTEX_SE3:QUAT " << i << ' ';
    write_pose(out, graph.pose(i));
    out << '\n';
  }
  out << "FIX 0\n";
  const Mat6 D = g2o_scaling();
  for (const PoseGraphEdge& e : graph.edges()) {
    out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ';
    write_pose(out, e.T_from_to);
    const Mat6 information = D * e.information * D;
    for (int r = 0; r < 6; ++r) {
      for (int c = r; c < 6; ++c) {
        out << ' ' << information(r, c);
      }
    }
    out << '\n';
  }
}

void write_g2o_file(const std::string& path, const PoseGraph& graph) {
  std::ofstream out(path);
  if (!out) {
    throw InputError("g2o: cannot write '" + path + "'");
  }
  write_g2o(out, graph);
}

PoseGraph parse_g2o(const std::string& text) {
  std::map<long long, core::Pose> vertices;
  std::vector<PoseGraphEdge> edges;
  std::vector<long long> fixed;
  std::istringstream lines(text);
  std::string line;
  Mat6 D_inverse = Mat6::Identity();
  D_inverse.bottomRightCorner<3, 3>() *= 0.5;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string tag;
    if (!(in >> tag)) {
      continue;
    }
    if (tag == "VERTEX_SE3:QUAT") {
      long long id = -1;
      if (!(in >> id) || id < 0) {
        throw InputError("g2o: malformed vertex id in line '" + line + "'");
      }
      vertices[id] = read_pose(in, line);
    } else if (tag == "EDGE_SE3:QUAT") {
      long long from = -1, to = -1;
      if (!(in >> from >> to) || from < 0 || to < 0) {
        throw InputError("g2o: malformed edge ids in line '" + line + "'");
      }
      PoseGraphEdge e;
      e.from = static_cast<std::size_t>(from);
      e.to = static_cast<std::size_t>(to);
      e.T_from_to = read_pose(in, line);
      Mat6 information;
      for (int r = 0; r < 6; ++r) {
        for (int c = r; c < 6; ++c) {
          if (!(in >> information(r, c))) {
            throw InputError("g2o: malformed information in line '" + line + "'");
          }
          information(c, r) = information(r, c);
        }
      }
      e.information = D_inverse * information * D_inverse;
      e.kind = (from - to == 1 || to - from == 1) ? EdgeKind::odometry : EdgeKind::loop;
      edges.push_back(e);
    } else if (tag == "FIX") {
      long long id = -1;
      while (in >> id) {
        fixed.push_back(id);
      }
    }
  }
  PoseGraph graph;
  long long expected = 0;
  for (const auto& [id, pose] : vertices) {
    if (id != expected++) {
      throw InputError("g2o: vertices must be numbered 0 ... n-1 (missing " +
                       std::to_string(expected - 1) + ")");
    }
    graph.add_node(pose);
  }
  for (const PoseGraphEdge& e : edges) {
    graph.add_edge(e);  // throws for unknown nodes or a bad information
  }
  if (!fixed.empty() && !vertices.empty()) {
    graph.set_fixed(0, false);
    for (const long long id : fixed) {
      if (id < 0 || static_cast<std::size_t>(id) >= graph.node_count()) {
        throw InputError("g2o: FIX of unknown vertex " + std::to_string(id));
      }
      graph.set_fixed(static_cast<std::size_t>(id), true);
    }
  }
  return graph;
}

PoseGraph read_g2o_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError("g2o: cannot read '" + path + "'");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_g2o(text.str());
}

}  // namespace ekfslam::loop
