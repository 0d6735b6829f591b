#include "ekfslam/report/run_record.hpp"

#include <algorithm>
#include <fstream>
#include <system_error>

#include "ekfslam/core/error.hpp"

namespace ekfslam::report {
namespace fs = std::filesystem;

namespace {

nlohmann::json read_summary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError("cannot read '" + file.string() +
                     "' (give the folder that `ekfslam run --out` wrote)");
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

RunStep parse_step(const nlohmann::json& j) {
  RunStep step;
  step.index = j.at("index").get<std::size_t>();
  step.timestamp = j.at("timestamp").get<double>();
  step.vro_failed = j.value("vro_failed", false);
  step.ms_total = j.value("ms_total", 0.0);
  step.has_filter = j.contains("consistency_tested");
  if (step.has_filter) {
    step.consistency_tested = j.at("consistency_tested").get<bool>();
    step.stable_features = j.at("stable_features").get<std::size_t>();
    step.pass_ratio = j.at("pass_ratio").get<double>();
    step.reset = j.at("reset").get<bool>();
    step.reset_reason = j.value("reset_reason", std::string());
    step.stable_nis = j.at("stable_nis").get<std::vector<double>>();
  }
  return step;
}

// Calls parse(json) for every non-empty line of a JSON-lines file; `what` names its lines
// in the error.
template <class Parse>
void read_json_lines(const fs::path& file, const char* what, Parse parse) {
  std::ifstream in(file);
  if (!in) {
    throw InputError("cannot read '" + file.string() +
                     "' (give the folder that `ekfslam run --out` wrote)");
  }
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) {
      continue;
    }
    try {
      parse(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file.string() + ":" + std::to_string(number) + ": not " + what + ": " +
                       e.what());
    }
  }
}

void read_log(const fs::path& file, RunRecord& run) {
  read_json_lines(file, "a log line of `ekfslam run`", [&](const nlohmann::json& j) {
    if (j.contains("frame_error")) {
      ++run.frame_errors;
    } else {
      run.steps.push_back(parse_step(j));
    }
  });
}

std::vector<LoopRecord> read_loops(const fs::path& file) {
  std::vector<LoopRecord> loops;
  read_json_lines(file, "a loop candidate of ekf-fr-lc", [&](const nlohmann::json& j) {
    loops.push_back({j.at("earlier_step").get<std::size_t>(), j.at("later_step").get<std::size_t>(),
                     j.at("matches").get<std::size_t>(), j.at("inliers").get<std::size_t>(),
                     j.at("inlier_rms_m").get<double>(), j.at("nis").get<double>(),
                     j.at("accepted").get<bool>(), j.at("reason").get<std::string>()});
  });
  return loops;
}

}  // namespace

std::vector<std::pair<Vec3, Vec3>> accepted_loop_positions(const RunRecord& run) {
  std::vector<std::pair<Vec3, Vec3>> out;
  if (!run.loops) {
    return out;
  }
  for (const LoopRecord& loop : *run.loops) {
    if (loop.accepted && loop.earlier_step < run.trajectory.size() &&
        loop.later_step < run.trajectory.size()) {
      out.push_back({run.trajectory[loop.earlier_step].T_world_cam.t,
                     run.trajectory[loop.later_step].T_world_cam.t});
    }
  }
  return out;
}

bool RunRecord::has_filter() const {
  return std::any_of(steps.begin(), steps.end(), [](const RunStep& s) { return s.has_filter; });
}

RunRecord read_run(const fs::path& dir, const std::optional<fs::path>& ground_truth_file) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("run folder '" + dir.string() +
                     "' does not exist (give folders that `ekfslam run --out` wrote)");
  }
  RunRecord run;
  run.dir = dir;
  run.name = fs::path(dir).lexically_normal().filename().string();
  if (run.name.empty()) {
    run.name = fs::path(dir).lexically_normal().parent_path().filename().string();
  }
  run.summary = read_summary(dir / "summary.json");
  run.method = run.summary.value("method", std::string("?"));
  read_log(dir / "log.jsonl", run);
  run.trajectory = io::read_tum_trajectory(dir / "trajectory.txt");
  if (fs::is_regular_file(dir / "pose_covariance.txt", ec)) {
    run.pose_covariances = io::read_pose_covariances(dir / "pose_covariance.txt");
  }
  if (fs::is_regular_file(dir / "loops.jsonl", ec)) {
    run.loops = read_loops(dir / "loops.jsonl");
  }
  if (fs::is_regular_file(dir / "trajectory_optimized.txt", ec)) {
    run.optimized_trajectory = io::read_tum_trajectory(dir / "trajectory_optimized.txt");
  }

  if (ground_truth_file) {
    run.ground_truth_file = *ground_truth_file;
  } else if (run.summary.contains("ground_truth") && run.summary["ground_truth"].is_string()) {
    const fs::path named = run.summary.at("ground_truth").get<std::string>();
    if (fs::is_regular_file(named, ec)) {
      run.ground_truth_file = named;
    } else {
      run.ground_truth_note = "summary.json names the ground truth '" + named.string() +
                              "', which is not there (give it with --gt)";
    }
  }
  if (!run.ground_truth_file.empty()) {
    run.ground_truth = io::read_tum_trajectory(run.ground_truth_file);
  }
  return run;
}

}  // namespace ekfslam::report
