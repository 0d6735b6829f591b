// `ekfslam eval --gt GT --est EST.txt [--cov COV.txt] [--json] [--max-dt S]`: ATE, RPE and
// EPEN of an estimated trajectory against ground truth (SPEC §9, docs/metrics.md), and with
// --cov the NEES of its poses and its jumps; GT is a TUM file or a dataset folder with ground
// truth. Without --gt, the loop-closure EPEN of the estimate alone (the paper's definition).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/jump_count.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/eval/trajectory_nees.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::app {
namespace {

struct EvalCommandOptions {
  std::string gt_file;
  std::string est_file;
  std::string cov_file;
  bool json = false;
  double max_dt_s = 0.02;
};

void print_metric(const char* label, double value, const char* format, const char* unit,
                  const char* note = "") {
  std::printf("%-17s ", label);
  if (std::isfinite(value)) {
    std::printf(format, value);
    std::printf(" %s%s\n", unit, note);
  } else {
    std::printf("n/a%s\n", note);
  }
}

void print_trajectory(const char* label, const std::string& file, const io::Trajectory& t) {
  std::printf("%-17s %s (%zu poses", label, file.c_str(), t.size());
  if (!t.empty()) {
    const auto [lo, hi] = std::minmax_element(
        t.begin(), t.end(), [](const io::StampedPose& a, const io::StampedPose& b) {
          return a.timestamp < b.timestamp;
        });
    std::printf(", %.6f .. %.6f s", lo->timestamp, hi->timestamp);
  }
  std::printf(")\n");
}

void print_loop(double error_m, double length_m, double epen_pct) {
  print_metric("loop closure:", error_m, "%.6f", "m", " (|last - first| of the estimate)");
  print_metric("estimate length:", length_m, "%.4f", "m");
  print_metric("loop EPEN:", epen_pct, "%.3f", "%",
               " (length from the estimate; meaningful for a closed loop)");
}

void print_metrics(const eval::TrajectoryMetrics& m) {
  std::printf("%-17s %zu (|dt| < %.3f s)\n", "pairs:", m.pairs, m.max_dt_s);
  print_metric("ATE rmse:", m.ate_rmse_m, "%.6f", "m");
  print_metric("ATE mean:", m.ate_mean_m, "%.6f", "m");
  print_metric("ATE median:", m.ate_median_m, "%.6f", "m");
  print_metric("ATE max:", m.ate_max_m, "%.6f", "m");
  if (m.ate_alignment_degenerate) {
    std::printf("%-17s positions collinear or coincident: rotation about their line is free\n",
                "ATE note:");
  }
  std::printf("%-17s %zu (delta %.3g s)\n", "RPE pairs:", m.rpe_pairs, m.rpe_delta_s);
  const char* rpe_note = m.rpe_pairs == 0 ? " (no pose pair one delta apart)" : "";
  print_metric("RPE trans rmse:", m.rpe_trans_rmse_m_per_s, "%.6f", "m/s", rpe_note);
  print_metric("RPE trans mean:", m.rpe_trans_mean_m_per_s, "%.6f", "m/s", rpe_note);
  print_metric("RPE rot rmse:", m.rpe_rot_rmse_deg_per_s, "%.4f", "deg/s", rpe_note);
  print_metric("RPE rot mean:", m.rpe_rot_mean_deg_per_s, "%.4f", "deg/s", rpe_note);
  print_metric("RPE rot gain:", m.rpe_rot_gain, "%.4f", "(1 = the true rotation)", rpe_note);
  print_metric("RPE trans gain:", m.rpe_trans_gain, "%.4f", "(1 = the true translation)", rpe_note);
  print_metric("endpoint error:", m.endpoint_error_m, "%.6f", "m",
               " (estimate started at the ground-truth pose)");
  print_metric("path length:", m.path_length_m, "%.4f", "m", " (ground truth)");
  print_metric("EPEN:", m.epen_pct, "%.3f", "%", " (length from the ground truth)");
  print_loop(m.loop_closure_error_m, m.est_path_length_m, m.loop_epen_pct);
}

void print_nees_line(const char* label, const eval::NeesStats& s) {
  if (!std::isfinite(s.mean)) {
    std::printf("%-17s n/a\n", label);
    return;
  }
  std::printf("%-17s mean %.3f, median %.3f, %.1f %% inside [%.3f, %.3f] (chi2 %g dof, 95 %%)\n",
              label, s.mean, s.median, 100.0 * s.inside_fraction, s.lower, s.upper, s.dof);
}

void print_nees(const eval::TrajectoryNees& n) {
  std::printf("%-17s %zu poses with a covariance (%zu not positive definite, skipped)\n",
              "NEES poses:", n.poses, n.skipped);
  print_nees_line("NEES pose:", n.pose);
  print_nees_line("NEES position:", n.position);
  print_nees_line("NEES rotation:", n.rotation);
}

void print_jumps(const eval::JumpCount& j) {
  std::printf(
      "%-17s %zu of %zu steps (%zu translation, %zu rotation) move more than the truth by > %g "
      "sigma; largest excess %.1f sigma (translation), %.1f sigma (rotation)\n",
      "jumps:", j.jumps, j.steps, j.translation_jumps, j.rotation_jumps, j.sigmas,
      j.max_translation_excess, j.max_rotation_excess);
}

/// The ground truth of --gt: a TUM trajectory file, or the ground truth of a dataset folder.
io::Trajectory read_ground_truth(const std::string& gt) {
  std::error_code ec;
  if (!std::filesystem::is_directory(gt, ec)) {
    return io::read_tum_trajectory(gt);
  }
  const auto dataset = io::open_dataset(gt);
  if (!dataset->ground_truth()) {
    throw InputError("dataset '" + gt + "' (" + io::to_string(dataset->format()) +
                     ") has no ground truth (no groundtruth.txt): give --gt a TUM trajectory "
                     "file, or leave --gt out for the loop EPEN of the estimate alone");
  }
  return *dataset->ground_truth();
}

int run_eval(const EvalCommandOptions& opt) {
  const io::Trajectory est = io::read_tum_trajectory(opt.est_file);
  if (opt.gt_file.empty()) {
    if (!opt.cov_file.empty()) {
      throw InputError("--cov needs --gt: the NEES compares the estimate with the ground truth");
    }
    const eval::LoopMetrics m = eval::evaluate_loop(est);
    if (opt.json) {
      nlohmann::json j = eval::to_json(m);
      j["est_file"] = opt.est_file;
      std::cout << j.dump(2) << "\n";
    } else {
      print_trajectory("estimate:", opt.est_file, est);
      print_loop(m.loop_closure_error_m, m.est_path_length_m, m.loop_epen_pct);
    }
    return 0;
  }

  const io::Trajectory gt = read_ground_truth(opt.gt_file);
  eval::EvalOptions options;
  options.max_dt_s = opt.max_dt_s;
  const eval::TrajectoryMetrics m = eval::evaluate_trajectory(gt, est, options);
  std::optional<eval::TrajectoryNees> nees;
  std::optional<eval::JumpCount> jumps;
  if (!opt.cov_file.empty()) {
    const io::PoseCovariances covariances = io::read_pose_covariances(opt.cov_file);
    nees = eval::evaluate_nees(gt, est, covariances, opt.max_dt_s);
    jumps = eval::count_jumps(gt, est, covariances, opt.max_dt_s);
  }
  if (opt.json) {
    nlohmann::json j = eval::to_json(m);
    if (nees) {
      j["nees"] = eval::to_json(*nees);
      j["jumps"] = eval::to_json(*jumps);
      j["cov_file"] = opt.cov_file;
    }
    j["gt_file"] = opt.gt_file;
    j["est_file"] = opt.est_file;
    std::cout << j.dump(2) << "\n";
  } else {
    print_trajectory("ground truth:", opt.gt_file, gt);
    print_trajectory("estimate:", opt.est_file, est);
    print_metrics(m);
    if (nees) {
      print_nees(*nees);
      print_jumps(*jumps);
    }
  }
  return 0;
}

}  // namespace

Subcommand add_eval_command(CLI::App& app) {
  auto opt = std::make_shared<EvalCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Trajectory metrics of an estimate: ATE, RPE and EPEN against ground truth (TUM "
      "trajectories), or the loop-closure EPEN of the estimate alone without --gt");
  cmd->add_option("--gt", opt->gt_file,
                  "Ground-truth trajectory (TUM format), or a dataset folder with ground truth")
      ->check(CLI::ExistingPath);
  cmd->add_option("--est", opt->est_file, "Estimated trajectory (TUM format)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--cov", opt->cov_file,
                  "Covariances of the estimated poses (the pose_covariance.txt of `ekfslam run`): "
                  "adds their NEES and the jumps against --gt")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of text");
  cmd->add_option("--max-dt", opt->max_dt_s,
                  "Largest time difference [s] for associating a ground-truth and an estimated "
                  "pose")
      ->check(CLI::Range(1e-6, 1e6, "POSITIVE"))
      ->capture_default_str();
  return {cmd, [opt] { return run_eval(*opt); }};
}

}  // namespace ekfslam::app
