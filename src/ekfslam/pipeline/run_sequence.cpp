#include "ekfslam/pipeline/run_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/stopwatch.hpp"
#include "ekfslam/frontend/visual_range_odometry.hpp"
#include "ekfslam/pipeline/ekf_slam.hpp"
#include "ekfslam/pipeline/vro_estimator.hpp"

namespace ekfslam::pipeline {
namespace {

/// The median of the positive differences of consecutive timestamps of frames [begin, end);
/// 0 when there is none.
double median_frame_period(const io::Dataset& dataset, std::size_t begin, std::size_t end) {
  std::vector<double> periods;
  for (std::size_t i = begin + 1; i < end; ++i) {
    const double dt = dataset.timestamp(i) - dataset.timestamp(i - 1);
    if (dt > 0.0) {
      periods.push_back(dt);
    }
  }
  if (periods.empty()) {
    return 0.0;
  }
  const auto middle = periods.begin() + static_cast<std::ptrdiff_t>(periods.size() / 2);
  std::nth_element(periods.begin(), middle, periods.end());
  return *middle;
}

}  // namespace

std::size_t frames_dropped(double dt_s, double period_s) {
  if (!(period_s > 0.0) || !(dt_s > 1.5 * period_s)) {
    return 0;
  }
  return static_cast<std::size_t>(std::lround(dt_s / period_s)) - 1;
}

std::vector<std::string> method_names() {
  return {"vro", "ekf", "ekf-fr"};
}

ConfigError unknown_method(const std::string& method, const std::vector<std::string>& known) {
  std::string names;
  for (const std::string& name : known) {
    names += (names.empty() ? "" : ", ") + name;
  }
  return ConfigError("unknown method '" + method + "' (known: " + names + ")");
}

std::unique_ptr<Estimator> make_estimator(const std::string& method, const MethodConfig& config,
                                          const core::Pose& T_world_cam0, std::uint64_t seed) {
  if (method == "vro") {
    return std::make_unique<VroEstimator>(config.vro, T_world_cam0, seed);
  }
  if (method == "ekf" || method == "ekf-fr") {
    return std::make_unique<EkfSlamEstimator>(config.vro, config.ekf, T_world_cam0, seed,
                                              method == "ekf-fr");
  }
  throw unknown_method(method, method_names());
}

core::Pose mounting_pose(const PipelineConfig& config) {
  core::Pose T;
  T.q = core::quat_from_rotation_vector(
      Vec3(config.mounting_tilt_deg * std::numbers::pi / 180.0, 0.0, 0.0));
  return T;
}

core::Pose initial_pose(const io::Dataset& dataset, std::size_t first_frame,
                        const PipelineConfig& config) {
  const auto& truth = dataset.ground_truth();
  if (truth && !truth->empty() && first_frame < dataset.size()) {
    const double t = dataset.timestamp(first_frame);
    const auto nearest = std::min_element(truth->begin(), truth->end(), [t](auto& a, auto& b) {
      return std::abs(a.timestamp - t) < std::abs(b.timestamp - t);
    });
    if (std::abs(nearest->timestamp - t) <= config.max_time_difference_s) {
      return nearest->T_world_cam;
    }
  }
  return mounting_pose(config);
}

FrameRange parse_frame_range(const std::string& text) {
  const auto colon = text.find(':');
  auto parse_index = [&](const std::string& part, std::size_t fallback) -> std::size_t {
    if (part.empty()) {
      return fallback;
    }
    std::size_t used = 0;
    long long value = -1;
    try {
      value = std::stoll(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || value < 0) {
      throw ConfigError("--frames '" + text + "': expected A:B with frame indices A < B");
    }
    return static_cast<std::size_t>(value);
  };
  if (colon == std::string::npos) {
    throw ConfigError("--frames '" + text + "': expected A:B, A: or :B");
  }
  FrameRange range;
  range.begin = parse_index(text.substr(0, colon), 0);
  range.end = parse_index(text.substr(colon + 1), range.end);
  if (range.end <= range.begin) {
    throw ConfigError("--frames '" + text + "': the end must be after the start");
  }
  return range;
}

FrameRange clamp_frame_range(FrameRange range, std::size_t frames) {
  range.end = std::min(range.end, frames);
  if (range.begin >= range.end) {
    throw ConfigError("the frame range starts at frame " + std::to_string(range.begin) +
                      " but the dataset has " + std::to_string(frames) +
                      " frames: start --frames below " + std::to_string(frames));
  }
  return range;
}

RunSummary run_sequence(const io::Dataset& dataset, Estimator& estimator, FrameRange range,
                        RunObserver& observer) {
  RunSummary summary;
  summary.method = estimator.name();
  range = clamp_frame_range(range, dataset.size());
  summary.frames = range.end - range.begin;
  const double period_s = median_frame_period(dataset, range.begin, range.end);

  double process_ms = 0.0, process_cpu_ms = 0.0, load_ms = 0.0;
  std::vector<std::pair<std::string, double>> stage_sums;
  for (std::size_t i = range.begin; i < range.end; ++i) {
    const core::TimePoint load_start = core::now();
    std::optional<io::Frame> frame;
    try {
      frame.emplace(dataset.frame(i));
    } catch (const InputError& e) {
      ++summary.frame_errors;
      observer.on_frame_error(i, dataset.timestamp(i), e.what());
      continue;
    }
    load_ms += core::ms_since(load_start);
    const core::TimePoint process_start = core::now();
    const double cpu_start = core::thread_cpu_ms();
    StepResult step = estimator.process(*frame);
    process_cpu_ms += core::thread_cpu_ms() - cpu_start;
    process_ms += core::ms_since(process_start);
    if (i > range.begin) {
      step.frames_dropped = frames_dropped(frame->timestamp - dataset.timestamp(i - 1), period_s);
    }
    ++summary.steps;
    summary.repeated_frames += step.repeated_frame() ? 1 : 0;
    summary.vro_failures += step.odometry_failed() ? 1 : 0;
    summary.frames_dropped += step.frames_dropped;
    if (step.filter) {
      ++summary.filter_steps;
      summary.resets += step.filter->reset ? 1 : 0;
      summary.mean_map_size += static_cast<double>(step.filter->map_size);
    }
    for (const auto& stage_time : step.ms_per_stage) {  // clang 14 cannot capture a binding
      auto it = std::find_if(stage_sums.begin(), stage_sums.end(),
                             [&](const auto& s) { return s.first == stage_time.first; });
      if (it == stage_sums.end()) {
        stage_sums.push_back(stage_time);
      } else {
        it->second += stage_time.second;
      }
    }
    observer.on_frame(i, *frame, step);
    observer.on_step(i, step);
  }
  if (summary.steps > 0) {
    const double n = static_cast<double>(summary.steps);
    summary.ms_per_frame = process_ms / n;
    summary.cpu_ms_per_frame = process_cpu_ms / n;
    summary.load_ms_per_frame = load_ms / n;
    summary.fps = summary.ms_per_frame > 0.0 ? 1000.0 / summary.ms_per_frame : 0.0;
    if (summary.filter_steps > 0) {
      summary.mean_map_size /= static_cast<double>(summary.filter_steps);
    }
    for (auto& [stage, sum] : stage_sums) {
      summary.ms_per_stage.emplace_back(stage, sum / n);
    }
  }
  return summary;
}

}  // namespace ekfslam::pipeline
