// `ekfslam run DATASET --method M --out DIR`: runs an estimator over a dataset and writes
// trajectory.txt, log.jsonl, summary.json (and pose_covariance.txt); on request also the overlay
// video or PNGs
// (--video, --frames-png) and the terrain map (--map).

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/methods/loop_methods.hpp"
#include "ekfslam/methods/methods.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "ekfslam/pipeline/run_writer.hpp"
#include "ekfslam/viz/colors.hpp"
#include "ekfslam/viz/map_image.hpp"
#include "ekfslam/viz/overlay_recorder.hpp"
#include "ekfslam/viz/ply_writer.hpp"
#include "progress_line.hpp"

namespace ekfslam::app {
namespace {

struct RunOptions {
  std::string dataset;
  std::string method = "vro";
  std::string config_file;
  std::uint64_t seed = 0;
  std::string frames;
  std::string out;
  int threads = 1;
  viz::RecorderOutputs overlay;  // --video, --frames-png, --video-fps
  std::string map;               // --map FILE.ply
  viz::VoxelMapConfig map_config;
  bool quiet = false;
};

// Adds every processed frame to the terrain map at the pose the run gave it.
class MapBuilder : public pipeline::RunObserver {
 public:
  explicit MapBuilder(viz::VoxelMap& map) : map_(map) {}
  void on_frame(std::size_t, const io::Frame& frame, const pipeline::StepResult& step) override {
    const core::TimePoint start = core::now();
    map_.add_frame(frame, step.T_world_cam);
    total_ms_ += core::ms_since(start);
    ++frames_;
  }
  double ms_per_frame() const { return frames_ > 0 ? total_ms_ / frames_ : 0.0; }
  void on_step(std::size_t, const pipeline::StepResult&) override {}
  void on_frame_error(std::size_t, double, const std::string&) override {}

 private:
  viz::VoxelMap& map_;
  double total_ms_ = 0.0;
  std::size_t frames_ = 0;
};

// Tells every observer (the run's files first), then the progress line.
class RunProgress : public pipeline::RunObserver {
 public:
  RunProgress(std::vector<pipeline::RunObserver*> observers, std::size_t first,
              ProgressLine& progress)
      : observers_(std::move(observers)), first_(first), progress_(progress) {}

  void on_frame(std::size_t index, const io::Frame& frame,
                const pipeline::StepResult& step) override {
    for (pipeline::RunObserver* observer : observers_) {
      observer->on_frame(index, frame, step);
    }
  }
  void on_step(std::size_t index, const pipeline::StepResult& step) override {
    for (pipeline::RunObserver* observer : observers_) {
      observer->on_step(index, step);
    }
    progress_.update(index - first_ + 1);
  }
  void on_frame_error(std::size_t index, double timestamp, const std::string& message) override {
    for (pipeline::RunObserver* observer : observers_) {
      observer->on_frame_error(index, timestamp, message);
    }
    progress_.update(index - first_ + 1);
  }

 private:
  std::vector<pipeline::RunObserver*> observers_;
  std::size_t first_;
  ProgressLine& progress_;
};

// FILE.ply and, next to it, FILE.png: the map from above with the run's trajectory (and the
// ground truth over the run's time span when the dataset has it).
void write_map(const viz::VoxelMap& map, double ms_per_frame, const std::string& method,
               const io::Trajectory& run, const io::Trajectory& truth,
               const std::filesystem::path& ply) {
  const std::vector<viz::MapPoint> points = map.points();
  viz::write_ply(ply, points);
  std::vector<viz::LabelledPath> paths;
  if (!truth.empty()) {
    paths.push_back({"ground truth", viz::positions_of(truth), viz::kGroundTruthColor});
  }
  paths.push_back({method, viz::positions_of(run), viz::path_color(0)});
  const std::filesystem::path png = std::filesystem::path(ply).replace_extension(".png");
  if (!cv::imwrite(png.string(),
                   viz::render_map_top_down(points, map.config().voxel_size_m, paths))) {
    throw InputError("cannot write " + png.string());
  }
  std::printf("wrote %s (%zu points in %.3f m voxels, %zu dropped; %.2f ms/frame to add) and %s\n",
              ply.c_str(), points.size(), map.config().voxel_size_m, map.points_dropped(),
              ms_per_frame, png.c_str());
}

// The map from the frames at the poses of `poses` (the optimized trajectory of a
// loop-closing method, after the run), matched by timestamp; frames without a pose or that
// fail to load are left out, as in the run. Returns the ms per frame added.
double map_at_poses(viz::VoxelMap& map, const io::Dataset& dataset, pipeline::FrameRange range,
                    const io::Trajectory& poses) {
  const core::TimePoint start = core::now();
  std::size_t next = 0, added = 0;
  for (std::size_t i = range.begin; i < range.end; ++i) {
    const double t = dataset.timestamp(i);
    while (next < poses.size() && poses[next].timestamp < t - 1e-6) {
      ++next;
    }
    if (next == poses.size() || poses[next].timestamp > t + 1e-6) {
      continue;  // no pose for this frame (it failed to load during the run)
    }
    try {
      map.add_frame(dataset.frame(i), poses[next].T_world_cam);
      ++added;
    } catch (const InputError&) {
      // As in the run: an unreadable frame has no pose.
    }
  }
  return added > 0 ? core::ms_since(start) / static_cast<double>(added) : 0.0;
}

int run_run(const RunOptions& opt) {
  cv::setNumThreads(opt.threads);
  const config::Config cfg =
      opt.config_file.empty() ? config::Config{} : config::load_config(opt.config_file);
  pipeline::FrameRange range;
  if (!opt.frames.empty()) {
    range = pipeline::parse_frame_range(opt.frames);
  }
  const auto dataset = io::open_dataset(opt.dataset, cfg.dataset);
  range = pipeline::clamp_frame_range(range, dataset->size());  // before --out is created
  const core::Pose T0 = pipeline::initial_pose(*dataset, range.begin, cfg.method.pipeline);
  const auto estimator = methods::make_estimator(opt.method, cfg.method, T0, opt.seed);

  pipeline::RunWriter writer(opt.out);
  methods::start_method_outputs(*estimator, opt.out);  // ekf-fr-lc: loops.jsonl as it goes
  std::vector<pipeline::RunObserver*> observers = {&writer};
  std::optional<viz::OverlayRecorder> recorder;
  if (!opt.overlay.video.empty() || !opt.overlay.png_dir.empty()) {
    viz::OverlayConfig overlay;
    overlay.gate_probability = cfg.method.ekf.icm.gate_probability;
    overlay.intensity = cfg.method.vro.features.intensity;
    recorder.emplace(opt.overlay, overlay);
    observers.push_back(&*recorder);
    estimator->set_record_features(true);
  }
  std::optional<viz::VoxelMap> map;
  std::optional<MapBuilder> map_builder;
  // A loop-closing method's map is built after the run, from its optimized poses (issue 17).
  const std::vector<std::string> loop_methods = methods::loop_method_names();
  const bool map_after_run =
      std::find(loop_methods.begin(), loop_methods.end(), opt.method) != loop_methods.end();
  if (!opt.map.empty()) {
    map.emplace(opt.map_config, cfg.method.vro.features.intensity);
    if (!map_after_run) {
      map_builder.emplace(*map);
      observers.push_back(&*map_builder);
    }
  }
  ProgressLine progress_line(progress_wanted(opt.quiet), opt.method, "frame",
                             range.end - range.begin);
  progress_line.update(0);
  RunProgress progress(observers, range.begin, progress_line);
  const pipeline::RunSummary summary =
      pipeline::run_sequence(*dataset, *estimator, range, progress);
  progress_line.clear();

  nlohmann::json extra = pipeline::dataset_provenance(*dataset);
  extra["seed"] = opt.seed;
  extra["first_frame"] = range.begin;
  extra["threads"] = opt.threads;
  extra["config"] = config::config_to_json(cfg);
  if (recorder) {
    recorder->finish();
    extra["overlay"] = {{"video", opt.overlay.video.string()},
                        {"codec", recorder->codec()},
                        {"png_dir", opt.overlay.png_dir.string()},
                        {"frames", recorder->frames_written()},
                        {"ms_per_frame", recorder->ms_per_frame()}};
  }
  if (nlohmann::json loop = methods::write_method_outputs(*estimator, opt.out); !loop.is_null()) {
    extra["loop"] = loop;  // ekf-fr-lc: trajectory_optimized.txt, loops.jsonl, graph.g2o
    std::printf("loop closure: %zu keyframes, %zu candidates, %zu loops accepted, %.1f ms\n",
                loop["keyframes"].get<std::size_t>(), loop["candidates"].get<std::size_t>(),
                loop["accepted_loops"].get<std::size_t>(), loop["loop_ms"].get<double>());
  }
  writer.finish(summary, extra);

  std::printf(
      "%s: %zu frames (%zu processed, %zu unreadable), %zu VRO failures, %zu repeated "
      "frames, %.2f ms/frame (%.1f frames/s)\n",
      summary.method.c_str(), summary.frames, summary.steps, summary.frame_errors,
      summary.vro_failures, summary.repeated_frames, summary.ms_per_frame, summary.fps);
  if (summary.filter_steps > 0) {
    std::printf("%zu resets, mean map size %.1f features\n", summary.resets, summary.mean_map_size);
  }
  const bool with_covariance = !writer.pose_covariances().empty();
  std::printf("wrote %s/{trajectory.txt, %slog.jsonl, summary.json}\n", opt.out.c_str(),
              with_covariance ? "pose_covariance.txt, " : "");
  if (recorder) {
    std::printf("overlay: %zu frames, %.2f ms/frame to draw and write", recorder->frames_written(),
                recorder->ms_per_frame());
    if (!opt.overlay.video.empty()) {
      std::printf(", video %s (%s)", opt.overlay.video.c_str(), recorder->codec().c_str());
    }
    if (!opt.overlay.png_dir.empty()) {
      std::printf(", PNGs in %s", opt.overlay.png_dir.c_str());
    }
    std::printf("\n");
  }
  if (map) {
    const std::optional<io::Trajectory> optimized =
        map_after_run ? methods::optimized_trajectory(*estimator) : std::nullopt;
    double map_ms = map_builder ? map_builder->ms_per_frame() : 0.0;
    if (optimized) {
      map_ms = map_at_poses(*map, *dataset, range, *optimized);
      std::printf("map from the optimized poses (trajectory_optimized.txt)\n");
    }
    const io::Trajectory& run = optimized ? *optimized : writer.trajectory();
    const io::Trajectory truth =
        dataset->ground_truth() && !run.empty()
            ? viz::poses_between(*dataset->ground_truth(), run.front().timestamp,
                                 run.back().timestamp, cfg.method.pipeline.max_time_difference_s)
            : io::Trajectory{};
    write_map(*map, map_ms, summary.method, run, truth, opt.map);
  }
  return 0;
}

}  // namespace

Subcommand add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run an estimator over a dataset; write trajectory.txt, log.jsonl, summary.json "
      "(and pose_covariance.txt for vro, ekf, ekf-fr)");
  cmd->add_option("dataset", opt->dataset, "Dataset folder (TUM RGB-D, ToF folder or SR4000)")
      ->required();
  cmd->add_option("--method", opt->method, "Estimator")
      ->check(CLI::IsMember(methods::method_names()))
      ->capture_default_str();
  cmd->add_option("--config", opt->config_file, "YAML configuration file (see config --dump)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", opt->seed, "Seed of every random draw (RANSAC, bootstrap, sampling)")
      ->capture_default_str();
  cmd->add_option("--frames", opt->frames, "Frame range A:B (B exclusive; A: or :B)");
  cmd->add_option("--out", opt->out, "Output folder (created if missing)")->required();
  cmd->add_option("--threads", opt->threads,
                  "Threads OpenCV may use (1 = one core, as the timing targets; 0 = all)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--video", opt->overlay.video,
                  "Overlay video of every step (.mp4 or .avi): the image with the predicted "
                  "features and search ellipses, the X-Z trajectory and map, the pass ratio, "
                  "resets and accepted loops (ekf-fr-lc)");
  cmd->add_option("--video-codec", opt->overlay.mp4_codec,
                  "Codec of a .mp4: mp4v (MPEG-4, ~3 ms CPU a frame) or avc1 (H.264, ~10x "
                  "the CPU, smaller, plays in browsers); .avi is MJPG")
      ->check(CLI::IsMember({"mp4v", "avc1"}))
      ->capture_default_str();
  cmd->add_option("--frames-png", opt->overlay.png_dir,
                  "Folder for the overlay of every step as frame_NNNNNN.png");
  cmd->add_option("--video-fps", opt->overlay.fps, "Frames per second of --video")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--map", opt->map,
                  "Terrain map: the frames' points at the run's poses (ekf-fr-lc: the optimized "
                  "poses), one per voxel, as binary PLY, plus a top-down PNG with the "
                  "trajectory next to it (FILE.png)");
  cmd->add_option("--voxel-size", opt->map_config.voxel_size_m, "Voxel size of --map [m]")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", opt->quiet, kQuietHelp);
  return {cmd, [opt] { return run_run(*opt); }};
}

}  // namespace ekfslam::app
