#include "ekfslam/report/report_runs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/ate.hpp"
#include "ekfslam/eval/trajectory_nees.hpp"

namespace ekfslam::report {
namespace {

std::vector<PlotPoint> position_error_over_time(const io::Trajectory& gt, const io::Trajectory& est,
                                                double time_origin) {
  const eval::EvalOptions options;  // the association evaluate_trajectory uses
  const auto pairs = eval::associate(gt, est, options.max_dt_s);
  const eval::AteResult ate = eval::compute_ate(gt, est, pairs);
  std::vector<PlotPoint> points;
  points.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    points.push_back({est[pairs[i].est].timestamp - time_origin, ate.errors_m[i]});
  }
  std::sort(points.begin(), points.end(),
            [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
  return points;
}

void evaluate(ReportRun& run, double time_origin) {
  const RunRecord& r = run.record;
  if (!r.ground_truth_note.empty()) {
    run.notes.push_back(r.ground_truth_note);
  }
  try {
    if (r.trajectory.size() >= 2) {
      run.loop = eval::evaluate_loop(r.trajectory);
    }
    if (r.ground_truth) {
      run.metrics = eval::evaluate_trajectory(*r.ground_truth, r.trajectory);
      run.position_error = position_error_over_time(*r.ground_truth, r.trajectory, time_origin);
      if (!r.pose_covariances.empty()) {
        const eval::PoseNeesSamples nees =
            eval::pose_nees_samples(*r.ground_truth, r.trajectory, r.pose_covariances);
        for (const eval::PoseNeesSample& s : nees.samples) {
          run.pose_nees.push_back({s.timestamp - time_origin, s.pose});
        }
      }
    }
  } catch (const InputError& e) {
    run.notes.push_back(std::string("not evaluated: ") + e.what());
  }
}

}  // namespace

std::string palette_colour(std::size_t index) {
  static constexpr std::array<const char*, 10> kTableau10 = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kTableau10[index % kTableau10.size()];
}

ReportRuns prepare_runs(std::vector<RunRecord> records) {
  ReportRuns out;
  out.time_origin = std::numeric_limits<double>::infinity();
  for (const RunRecord& r : records) {
    for (const RunStep& step : r.steps) {
      out.time_origin = std::min(out.time_origin, step.timestamp);
    }
  }
  if (!std::isfinite(out.time_origin)) {
    out.time_origin = 0.0;
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto same_method = std::count_if(records.begin(), records.end(), [&](const RunRecord& r) {
      return r.method == records[i].method;
    });
    ReportRun run;
    run.label = same_method > 1 ? records[i].method + " · " + records[i].name : records[i].method;
    run.colour = palette_colour(i);
    out.runs.push_back(std::move(run));
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    out.runs[i].record = std::move(records[i]);
  }
  for (ReportRun& run : out.runs) {
    evaluate(run, out.time_origin);
  }
  return out;
}

}  // namespace ekfslam::report
