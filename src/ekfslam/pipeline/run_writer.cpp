#include "ekfslam/pipeline/run_writer.hpp"

#include <cmath>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/io/output_folder.hpp"

namespace ekfslam::pipeline {
namespace {

nlohmann::json stage_times_to_json(const StageTimes& times) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [stage, ms] : times) {
    out[stage] = ms;
  }
  return out;
}

bool is_finite(const core::Pose& T) {
  return T.t.allFinite() && T.q.allFinite();
}

}  // namespace

nlohmann::json step_to_json(std::size_t frame_index, const StepResult& step) {
  nlohmann::json j;
  j["index"] = frame_index;
  j["timestamp"] = step.timestamp;
  j["keypoints"] = step.keypoints;
  j["detection_passes"] = step.detection_passes;
  j["range_compensated"] = step.range_compensated;
  if (std::isfinite(step.amplitude_falloff)) {  // measured (intensity_range_compensation: auto)
    j["amplitude_falloff"] = step.amplitude_falloff;
  }
  j["matches"] = step.matches;
  j["inliers"] = step.inliers;
  j["vro_status"] = step.vro_status;
  j["vro_failed"] = step.vro_failed;
  j["vro_retried"] = step.vro_retried;
  j["vro_guided"] = step.vro_guided;
  j["vro_guided_prior"] = step.vro_guided_prior;
  j["frames_dropped"] = step.frames_dropped;
  j["ms_per_stage"] = stage_times_to_json(step.ms_per_stage);
  j["ms_total"] = step.total_ms();
  if (!step.loops_accepted.empty()) {  // ekf-fr-lc: the earlier steps of its accepted loops
    j["loops_accepted"] = step.loops_accepted;
  }
  if (is_finite(step.T_world_cam)) {
    const auto& t = step.T_world_cam.t;
    const auto& q = step.T_world_cam.q;
    j["position"] = {t.x(), t.y(), t.z()};
    j["orientation_wxyz"] = {q[0], q[1], q[2], q[3]};
  } else {
    j["pose_invalid"] = true;
  }
  if (step.filter) {
    const FilterDiagnostics& f = *step.filter;
    j["map_size"] = f.map_size;
    j["predicted_visible"] = f.predicted_visible;
    j["icms"] = f.icms;
    j["liis"] = f.liis;
    j["hiis"] = f.hiis;
    j["ransac_hypotheses"] = f.hypotheses;
    if (f.update_iterations > 0) {  // only with ekf.update_iterations > 1
      j["update_iterations"] = f.update_iterations;
    }
    j["update"] = to_string(f.update);
    j["odometry_d2"] = f.odometry_d2;
    j["pixel_sigma_px"] = f.pixel_sigma_px;
    j["landmark_drift_px"] = f.landmark_drift_px;
    j["range_sigma_scale"] = f.range_sigma_scale;
    j["odometry_inflation"] = f.odometry_inflation;
    if (f.range_updates > 0 || f.range_rejected > 0) {  // only with ekf.observe_range
      j["range_updates"] = f.range_updates;
      j["range_rejected"] = f.range_rejected;
      j["range_nis_sum"] = f.range_nis_sum;
    }
    j["features_added"] = f.features_added;
    j["features_removed"] = f.features_removed;
    j["consistency_tested"] = f.tested;
    j["stable_features"] = f.stable_features;
    j["pass_ratio"] = f.pass_ratio;
    j["failure_p_value"] = f.failure_p_value;
    j["reset"] = f.reset;
    if (f.reset) {
      j["reset_reason"] = f.reset_reason;
    }
    j["stable_nis"] = f.stable_nis;
    j["covariance_repaired"] = f.covariance_repaired;
  }
  if (step.pose_covariance) {
    const Eigen::Matrix<double, 7, 1> diag = step.pose_covariance->diagonal();
    j["pose_covariance_diagonal"] = std::vector<double>(diag.data(), diag.data() + diag.size());
  }
  return j;
}

nlohmann::json dataset_provenance(const io::Dataset& dataset) {
  nlohmann::json j;
  j["dataset"] = dataset.root().string();
  if (dataset.ground_truth()) {
    j["ground_truth"] = dataset.ground_truth_file().string();
  }
  return j;
}

nlohmann::json summary_to_json(const RunSummary& s, const nlohmann::json& extra) {
  nlohmann::json j;
  j["method"] = s.method;
  j["frames"] = s.frames;
  j["steps"] = s.steps;
  j["frame_errors"] = s.frame_errors;
  j["vro_failures"] = s.vro_failures;
  j["repeated_frames"] = s.repeated_frames;
  j["frames_dropped"] = s.frames_dropped;
  j["ms_per_frame"] = s.ms_per_frame;
  j["cpu_ms_per_frame"] = s.cpu_ms_per_frame;
  j["load_ms_per_frame"] = s.load_ms_per_frame;
  j["ms_per_stage"] = stage_times_to_json(s.ms_per_stage);
  j["fps"] = s.fps;
  if (s.filter_steps > 0) {
    j["resets"] = s.resets;
    j["mean_map_size"] = s.mean_map_size;
  }
  for (const auto& [key, value] : extra.items()) {
    j[key] = value;
  }
  return j;
}

RunWriter::RunWriter(const std::filesystem::path& out_dir) : dir_(out_dir) {
  io::create_output_folder(dir_);
  log_.open(dir_ / "log.jsonl");
  if (!log_) {
    throw InputError("cannot write '" + (dir_ / "log.jsonl").string() +
                     "' (give --out a folder you can write)");
  }
}

void RunWriter::on_step(std::size_t frame_index, const StepResult& step) {
  log_ << step_to_json(frame_index, step).dump() << '\n';
  if (is_finite(step.T_world_cam)) {
    trajectory_.push_back({step.timestamp, step.T_world_cam});
    if (step.pose_covariance) {
      covariances_.push_back({step.timestamp, core::minimal_pose_covariance(
                                                  step.T_world_cam.q, *step.pose_covariance)});
    }
  }
}

void RunWriter::on_frame_error(std::size_t frame_index, double timestamp,
                               const std::string& message) {
  nlohmann::json j;
  j["index"] = frame_index;
  j["timestamp"] = timestamp;
  j["frame_error"] = message;
  log_ << j.dump() << '\n';
}

void RunWriter::finish(const RunSummary& summary, const nlohmann::json& extra) {
  log_.flush();
  io::write_tum_trajectory(dir_ / "trajectory.txt", trajectory_);
  if (!covariances_.empty()) {
    io::write_pose_covariances(dir_ / "pose_covariance.txt", covariances_);
  }
  std::ofstream out(dir_ / "summary.json");
  out << summary_to_json(summary, extra).dump(2) << '\n';
  if (!out || !log_) {
    throw InputError("cannot write the run's files in '" + dir_.string() + "'");
  }
}

}  // namespace ekfslam::pipeline
