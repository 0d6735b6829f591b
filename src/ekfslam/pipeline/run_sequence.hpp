#pragma once
// Runs an estimator over a dataset (or a range of its frames) and reports each step.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"

namespace ekfslam::pipeline {

/// The estimators of this module: vro, ekf, ekf-fr (methods/methods.hpp adds the OpenCV
/// baselines).
std::vector<std::string> method_names();

/// ConfigError "unknown method 'METHOD' (known: a, b, ...)".
ConfigError unknown_method(const std::string& method, const std::vector<std::string>& known);

/// Builds the estimator of `method` (one of method_names()); throws ConfigError naming the
/// known methods for an unknown one, and for an invalid configuration.
std::unique_ptr<Estimator> make_estimator(const std::string& method, const MethodConfig& config,
                                          const core::Pose& T_world_cam0, std::uint64_t seed);

/// The first pose without ground truth: identity rotated by the mounting tilt (SPEC §1).
core::Pose mounting_pose(const PipelineConfig& config);

/// The pose of frame `first_frame`: the ground-truth pose at its timestamp when the dataset
/// has ground truth there (so trajectories are directly comparable), else mounting_pose().
core::Pose initial_pose(const io::Dataset& dataset, std::size_t first_frame,
                        const PipelineConfig& config);

/// Frames [begin, end) of a dataset; end is clamped to its size.
struct FrameRange {
  std::size_t begin = 0;
  std::size_t end = std::numeric_limits<std::size_t>::max();
};

/// Parses "A:B", "A:" or ":B" (frame indices, B exclusive); throws ConfigError otherwise.
FrameRange parse_frame_range(const std::string& text);

/// `range` with its end clamped to a dataset of `frames` frames; throws ConfigError naming
/// the first valid start when the range starts at or after the end.
FrameRange clamp_frame_range(FrameRange range, std::size_t frames);

/// Told about every frame of a run, in order.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_step(std::size_t frame_index, const StepResult& step) = 0;
  /// The frame a step came from, told just before on_step, for observers that draw or map
  /// it (viz/); the default ignores it.
  virtual void on_frame(std::size_t /*frame_index*/, const io::Frame& /*frame*/,
                        const StepResult& /*step*/) {}
  /// A frame that could not be loaded (corrupt or missing file): it gets no pose.
  virtual void on_frame_error(std::size_t frame_index, double timestamp,
                              const std::string& message) = 0;
};

struct RunSummary {
  std::string method;
  std::size_t frames = 0;        ///< frames in the range
  std::size_t steps = 0;         ///< frames processed (with a pose)
  std::size_t frame_errors = 0;  ///< frames that failed to load
  /// Steps whose odometry failed; repeated frames do not count (see repeated_frames).
  std::size_t vro_failures = 0;
  /// Steps whose frame repeats the previous one exactly (vro_status frozen_frame: a stalled
  /// sensor, 7-Scenes' byte-identical frames): no new measurement, the estimate holds.
  std::size_t repeated_frames = 0;
  std::size_t frames_dropped = 0;  ///< sum of StepResult::frames_dropped
  double ms_per_frame = 0.0;       ///< mean time of Estimator::process
  /// Mean CPU time of the calling thread in Estimator::process: the step's compute cost
  /// when OpenCV runs on one thread, not inflated by other processes sharing the cores.
  double cpu_ms_per_frame = 0.0;
  double load_ms_per_frame = 0.0;  ///< mean time to read a frame from disk
  StageTimes ms_per_stage;         ///< mean per stage
  double fps = 0.0;                ///< 1000 / ms_per_frame
  // EKF methods only
  std::size_t filter_steps = 0;  ///< steps with filter diagnostics
  std::size_t resets = 0;
  double mean_map_size = 0.0;
};

/// The frames missing between two frames `dt_s` apart when the sensor's frame period is
/// `period_s`: 0 up to 1.5 periods, else round(dt / period) − 1 (0 when period_s ≤ 0).
std::size_t frames_dropped(double dt_s, double period_s);

/// Runs `estimator` over the frames of `range`, telling `observer` about each. The frame
/// period that frames_dropped() judges gaps by is the median timestamp difference of the
/// range.
RunSummary run_sequence(const io::Dataset& dataset, Estimator& estimator, FrameRange range,
                        RunObserver& observer);

}  // namespace ekfslam::pipeline
