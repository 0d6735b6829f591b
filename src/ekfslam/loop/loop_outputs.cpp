#include "ekfslam/loop/loop_outputs.hpp"

#include <fstream>
#include <memory>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/loop/g2o_file.hpp"

namespace ekfslam::loop {

nlohmann::json to_json(const LoopCandidate& c) {
  nlohmann::json j = {{"earlier", c.earlier},
                      {"later", c.later},
                      {"earlier_step", c.earlier_step},
                      {"later_step", c.later_step},
                      {"reach_d2", c.reach_d2},
                      {"matches", c.matches},
                      {"inliers", c.inliers},
                      {"inlier_rms_m", c.inlier_rms_m},
                      {"nis", c.nis},
                      {"graph_nis", c.graph_nis},
                      {"accepted", c.accepted()},
                      {"reason", to_string(c.outcome)}};
  if (c.outcome == CandidateOutcome::accepted || c.outcome == CandidateOutcome::nis ||
      c.outcome == CandidateOutcome::no_covariance) {
    const Quat& q = c.T_earlier_later.q;
    j["T_earlier_later"] = {c.T_earlier_later.t.x(),
                            c.T_earlier_later.t.y(),
                            c.T_earlier_later.t.z(),
                            q[1],
                            q[2],
                            q[3],
                            q[0]};
  }
  return j;
}

void stream_loop_candidates(const std::filesystem::path& dir, LoopClosingEstimator& estimator) {
  const std::filesystem::path path = dir / "loops.jsonl";
  auto out = std::make_shared<std::ofstream>(path);
  if (!*out) {
    throw InputError("cannot write " + path.string());
  }
  estimator.set_candidate_sink([out, path](const LoopCandidate& c) {
    *out << to_json(c).dump() << '\n' << std::flush;
    if (!*out) {
      throw InputError("cannot write " + path.string());
    }
  });
}

nlohmann::json write_loop_outputs(const std::filesystem::path& dir,
                                  const LoopClosingEstimator& estimator) {
  io::write_tum_trajectory(dir / "trajectory_optimized.txt", estimator.optimized_trajectory());
  const LoopClosure& loop = estimator.loop_closure();
  write_g2o_file((dir / "graph.g2o").string(), loop.final_graph());  // as trajectory_optimized
  if (!estimator.has_candidate_sink()) {
    std::ofstream loops(dir / "loops.jsonl");
    if (!loops) {
      throw InputError("cannot write " + (dir / "loops.jsonl").string());
    }
    for (const LoopCandidate& c : estimator.candidates()) {
      loops << to_json(c).dump() << '\n';
    }
  }
  double optimize_ms = 0.0;
  for (const PoseGraphSummary& s : loop.optimizations()) {
    optimize_ms += s.solve_ms;
  }
  const std::size_t kept = loop.kept_keyframes().size();
  return {{"keyframes", loop.keyframe_count()},
          {"kept_keyframes", kept},
          {"keyframe_bytes", loop.keyframe_bytes()},
          {"bytes_per_keyframe", kept > 0 ? loop.keyframe_bytes() / kept : 0},
          {"released_keyframes", loop.released_keyframes()},
          {"processes", estimator.ended_processes() + 1},
          {"merged_keyframes", loop.merged_keyframes()},
          {"nodes", loop.graph().node_count()},
          {"edges", loop.graph().edges().size()},
          {"reachable_pairs", loop.reachable_pairs()},
          {"candidates", estimator.candidate_count()},
          {"accepted_loops", loop.accepted_loops()},
          {"optimizations", loop.optimizations().size()},
          {"loop_ms", estimator.loop_ms()},
          {"optimize_ms", optimize_ms}};
}

}  // namespace ekfslam::loop
