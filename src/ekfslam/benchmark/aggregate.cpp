#include "ekfslam/benchmark/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ekfslam::benchmark {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The values of one metric over a row's successful runs.
struct Samples {
  std::vector<double> ate, rpe_t, rpe_r, epen, gap, nees, jumps, resets, failures, repeated, ms,
      cpu_ms, fps;

  void add(const JobResult& r, const Sequence& sequence) {
    const auto& m = r.metrics;
    ate.push_back(m ? m->ate_rmse_m : kNaN);
    rpe_t.push_back(m ? m->rpe_trans_rmse_m_per_s : kNaN);
    rpe_r.push_back(m ? m->rpe_rot_rmse_deg_per_s : kNaN);
    epen.push_back(m && sequence.is_loop ? m->epen_pct : kNaN);
    gap.push_back(r.loop.loop_closure_error_m);
    nees.push_back(r.nees ? r.nees->pose.median : kNaN);
    jumps.push_back(r.jumps ? static_cast<double>(r.jumps->jumps) : kNaN);
    resets.push_back(r.summary.filter_steps > 0 ? static_cast<double>(r.summary.resets) : kNaN);
    failures.push_back(static_cast<double>(r.summary.vro_failures));
    repeated.push_back(static_cast<double>(r.summary.repeated_frames));
    ms.push_back(r.summary.ms_per_frame);
    cpu_ms.push_back(r.summary.cpu_ms_per_frame);
    fps.push_back(r.summary.fps);
  }
};

// The result as its optimized trajectory's row sees it.
JobResult optimized_view(const JobResult& r) {
  JobResult view = r;
  view.job.method = optimized_row_name(r.job.method);
  view.metrics = r.optimized_metrics;
  view.loop = *r.optimized_loop;
  view.nees.reset();
  view.jumps.reset();
  view.optimized_metrics.reset();
  view.optimized_loop.reset();
  return view;
}

// The results with each optimized trajectory after its run, as a result of its own.
std::vector<JobResult> with_optimized_views(const std::vector<JobResult>& results) {
  std::vector<JobResult> all;
  all.reserve(results.size());
  for (const JobResult& r : results) {
    all.push_back(r);
    if (r.optimized_loop) {
      all.push_back(optimized_view(r));
    }
  }
  return all;
}

}  // namespace

std::string optimized_row_name(const std::string& method) {
  return method + " (optimized)";
}

Statistic statistic(const std::vector<double>& values) {
  Statistic s;
  double sum = 0.0;
  for (const double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++s.n;
    }
  }
  if (s.n == 0) {
    return s;
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n > 1) {
    double squares = 0.0;
    for (const double v : values) {
      if (std::isfinite(v)) {
        squares += (v - s.mean) * (v - s.mean);
      }
    }
    s.std = std::sqrt(squares / static_cast<double>(s.n - 1));
  }
  return s;
}

std::vector<MethodRow> aggregate(const std::vector<Sequence>& sequences,
                                 const std::vector<JobResult>& results) {
  std::vector<MethodRow> rows;
  std::vector<Samples> samples;
  for (const JobResult& r : with_optimized_views(results)) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const MethodRow& row) {
      return row.sequence == r.job.sequence && row.method == r.job.method;
    });
    if (it == rows.end()) {
      MethodRow row;
      row.sequence = r.job.sequence;
      row.method = r.job.method;
      row.seeded = r.job.seed.has_value();
      rows.push_back(row);
      samples.emplace_back();
      it = rows.end() - 1;
    }
    MethodRow& row = *it;
    ++row.runs;
    if (!r.ok()) {
      ++row.failed_runs;
      row.errors.push_back(r.error);
      continue;
    }
    row.frames = r.summary.frames;
    samples[static_cast<std::size_t>(it - rows.begin())].add(r, sequences.at(r.job.sequence));
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Samples& s = samples[i];
    MethodRow& row = rows[i];
    row.ate_rmse_m = statistic(s.ate);
    row.rpe_trans_m_per_s = statistic(s.rpe_t);
    row.rpe_rot_deg_per_s = statistic(s.rpe_r);
    row.epen_pct = statistic(s.epen);
    row.loop_gap_m = statistic(s.gap);
    row.nees_median = statistic(s.nees);
    row.jumps = statistic(s.jumps);
    row.resets = statistic(s.resets);
    row.failures = statistic(s.failures);
    row.repeated_frames = statistic(s.repeated);
    row.ms_per_frame = statistic(s.ms);
    row.cpu_ms_per_frame = statistic(s.cpu_ms);
    row.fps = statistic(s.fps);
  }
  return rows;
}

const MethodRow* find_row(const std::vector<MethodRow>& rows, std::size_t sequence,
                          const std::string& method) {
  for (const MethodRow& row : rows) {
    if (row.sequence == sequence && row.method == method) {
      return &row;
    }
  }
  return nullptr;
}

double mean_of(const MethodRow* row, const Statistic MethodRow::*field) {
  return row != nullptr ? (row->*field).mean : kNaN;
}

}  // namespace ekfslam::benchmark
