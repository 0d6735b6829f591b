// ekfslam.run_dataset(): an estimator over a dataset's frames as `ekfslam run` runs it, with
// an optional progress callback called at a bounded rate.

#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "ekfslam/config/config.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/progress.hpp"
#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/run_sequence.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;

namespace ekfslam::python {
namespace {

// Collects the poses and tells `progress` (done, total): at the first frame, at most every
// interval after it, and at the last. A Python exception raised in it, or a signal such as
// Ctrl-C, stops the run there and reaches the caller.
class PythonRun : public pipeline::RunObserver {
 public:
  PythonRun(std::size_t first, std::size_t total, py::object progress, double interval_s)
      : first_(first), progress_(std::move(progress)), meter_(total, interval_s) {}

  void on_step(std::size_t index, const pipeline::StepResult& step) override {
    trajectory_.push_back({step.timestamp, step.T_world_cam});
    report(index);
  }
  void on_frame_error(std::size_t index, double, const std::string&) override { report(index); }

  const io::Trajectory& trajectory() const { return trajectory_; }

 private:
  void report(std::size_t index) {
    if (PyErr_CheckSignals() != 0) {
      throw py::error_already_set();
    }
    const std::size_t done = index - first_ + 1;
    if (!progress_.is_none() && meter_.update(done)) {
      progress_(done, meter_.total());
    }
  }

  std::size_t first_;
  py::object progress_;
  core::ProgressMeter meter_;
  io::Trajectory trajectory_;
};

py::dict run_dataset(const std::string& path, const std::string& method,
                     const std::optional<std::string>& config, std::uint64_t seed,
                     const std::optional<std::pair<std::size_t, std::size_t>>& frames,
                     const std::optional<std::string>& format, std::optional<double> depth_scale,
                     const py::object& progress, double progress_interval_s) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    throw py::type_error("progress: expected a callable (done, total) or None");
  }
  require_config(progress_interval_s >= 0.0, "progress_interval_s", ">= 0", progress_interval_s);
  config::Config cfg = config ? config::load_config(*config) : config::Config{};
  if (format) {
    cfg.dataset.format = io::parse_dataset_format(*format);
    if (!cfg.dataset.format) {
      throw ConfigError("format '" + *format + "': not a dataset format");
    }
  }
  if (depth_scale) {
    cfg.dataset.depth_scale = depth_scale;
  }
  const auto dataset = io::open_dataset(path, cfg.dataset);
  pipeline::FrameRange range;
  if (frames) {
    range = {frames->first, frames->second};
    if (range.end <= range.begin) {
      throw ConfigError("frames (" + std::to_string(range.begin) + ", " +
                        std::to_string(range.end) + "): the end must be after the start");
    }
  }
  range = pipeline::clamp_frame_range(range, dataset->size());
  const core::Pose T0 = pipeline::initial_pose(*dataset, range.begin, cfg.method.pipeline);
  const auto estimator = pipeline::make_estimator(method, cfg.method, T0, seed);

  PythonRun run(range.begin, range.end - range.begin, progress, progress_interval_s);
  const pipeline::RunSummary summary = pipeline::run_sequence(*dataset, *estimator, range, run);

  py::dict result;
  result["trajectory"] = to_array(run.trajectory());
  result["method"] = summary.method;
  result["first_frame"] = range.begin;
  result["frames"] = summary.frames;
  result["steps"] = summary.steps;
  result["frame_errors"] = summary.frame_errors;
  result["vro_failures"] = summary.vro_failures;
  result["repeated_frames"] = summary.repeated_frames;
  result["resets"] = summary.resets;
  result["mean_map_size"] = summary.mean_map_size;
  result["ms_per_frame"] = summary.ms_per_frame;
  result["fps"] = summary.fps;
  return result;
}

}  // namespace

void add_run(py::module_& m) {
  m.def("run_dataset", &run_dataset, py::arg("path"), py::arg("method") = "ekf-fr",
        py::arg("config") = py::none(), py::arg("seed") = 0, py::arg("frames") = py::none(),
        py::arg("format") = py::none(), py::arg("depth_scale") = py::none(),
        py::arg("progress") = py::none(), py::arg("progress_interval_s") = 0.1,
        "Runs `method` (vro, ekf, ekf-fr) over the dataset at `path` as `ekfslam run` does "
        "(frames: (begin, end), end exclusive; config: a YAML file). Returns a dict: "
        "trajectory (N×8 [t, x, y, z, qx, qy, qz, qw]), frames, steps, vro_failures, resets, "
        "ms_per_frame, ... progress: None or a callable(done, total), called after the first "
        "frame, at most every progress_interval_s seconds after it and after the last frame; "
        "an exception raised in it stops the run and propagates.");
}

}  // namespace ekfslam::python
