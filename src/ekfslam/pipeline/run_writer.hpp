#pragma once
// Writes what a run produced into its output folder:
//   trajectory.txt  TUM trajectory (T_world_cam), one pose per processed frame
//   pose_covariance.txt  the covariance of each pose of trajectory.txt, where the method has
//                   one (io/pose_covariance_file.hpp), for `ekfslam eval --cov`
//   log.jsonl       one JSON object per frame (see step_to_json)
//   summary.json    the run's figures (RunSummary) plus what the caller adds (seed, config)

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>

#include "ekfslam/io/pose_covariance_file.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"

namespace ekfslam::pipeline {

/// The log line of one step: index, timestamp, keypoints, matches, inliers, vro_status,
/// vro_failed, ms_per_stage, ms_total, the pose, and the pose covariance diagonal where the
/// method has one.
nlohmann::json step_to_json(std::size_t frame_index, const StepResult& step);

/// The summary.json entries that say where a run's data came from: "dataset" (its folder)
/// and, when it has ground truth, "ground_truth" (that file), for `ekfslam report`.
nlohmann::json dataset_provenance(const io::Dataset& dataset);

/// summary.json's content: every RunSummary field, then the entries of `extra`.
nlohmann::json summary_to_json(const RunSummary& summary, const nlohmann::json& extra);

class RunWriter : public RunObserver {
 public:
  /// Creates `out_dir` (and parents) and opens log.jsonl; throws InputError naming the
  /// folder when it cannot be created or written.
  explicit RunWriter(const std::filesystem::path& out_dir);

  void on_step(std::size_t frame_index, const StepResult& step) override;
  void on_frame_error(std::size_t frame_index, double timestamp,
                      const std::string& message) override;

  /// Writes trajectory.txt, pose_covariance.txt (when a step had a covariance) and
  /// summary.json.
  void finish(const RunSummary& summary, const nlohmann::json& extra);

  const io::Trajectory& trajectory() const { return trajectory_; }
  /// The covariance of each pose of trajectory() that has one (minimal coordinates).
  const io::PoseCovariances& pose_covariances() const { return covariances_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::ofstream log_;
  io::Trajectory trajectory_;
  io::PoseCovariances covariances_;
};

}  // namespace ekfslam::pipeline
