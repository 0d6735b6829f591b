// The consistency timeline and the NIS histogram of the runs that ran the consistency test.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/filter/consistency_monitor.hpp"
#include "ekfslam/filter/filter_ransac.hpp"
#include "ekfslam/report/histogram.hpp"
#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/report_sections.hpp"

namespace ekfslam::report {
namespace {

constexpr double kNisPlotMax = 10.0;
constexpr int kNisBins = 40;
constexpr double kNisDof = 2.0;  // an observation is a pixel: 2 degrees of freedom

// The consistency settings the run used (summary.json "config"), defaults where absent.
filter::ConsistencyConfig consistency_config(const nlohmann::json& summary) {
  filter::ConsistencyConfig config;
  const auto c = summary.find("config");
  if (c == summary.end() || !c->contains("consistency")) {
    return config;
  }
  const nlohmann::json& j = c->at("consistency");
  config.pass_ratio = j.value("pass_ratio", config.pass_ratio);
  config.min_tracked_steps = j.value("min_tracked_steps", config.min_tracked_steps);
  config.lower_probability = j.value("lower_probability", config.lower_probability);
  config.upper_probability = j.value("upper_probability", config.upper_probability);
  if (j.value("bounds", std::string("paper")) == "exact") {
    config.bounds = filter::ConsistencyBounds::exact;
  }
  return config;
}

// The χ²₂ gate of stage E the run's HII passed (summary.json "config"), default where absent.
double hii_gate(const nlohmann::json& summary) {
  double probability = filter::FilterRansacConfig{}.hii_gate_probability;
  const auto c = summary.find("config");
  if (c != summary.end() && c->contains("ekf")) {
    probability = c->at("ekf").value("hii_gate_probability", probability);
  }
  return core::chi_square_quantile(probability, kNisDof);
}

bool ran_consistency_test(const ReportRun& run) {
  return std::any_of(run.record.steps.begin(), run.record.steps.end(),
                     [](const RunStep& s) { return s.consistency_tested; });
}

// Dashed vertical lines at the resets, one series per reason.
void add_resets(SvgPlot& plot, const ReportRun& run, double time_origin) {
  std::map<std::string, std::vector<double>> by_reason;
  for (const RunStep& step : run.record.steps) {
    if (step.reset) {
      by_reason[step.reset_reason.empty() ? "unknown" : step.reset_reason].push_back(
          step.timestamp - time_origin);
    }
  }
  for (auto& [reason, times] : by_reason) {
    const std::string label = "reset: " + reason + " (" + std::to_string(times.size()) + ")";
    plot.add_vertical_lines(label, std::move(times),
                            reason == "consistency" ? "#d62728" : "#7f7f7f");
  }
}

std::string timeline_figures(const ReportRun& run, double time_origin) {
  const filter::ConsistencyConfig config = consistency_config(run.record.summary);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PlotPoint> pass_ratio;
  std::vector<PlotPoint> stable;
  std::size_t tested = 0;
  for (const RunStep& step : run.record.steps) {
    const double t = step.timestamp - time_origin;
    pass_ratio.push_back({t, step.consistency_tested ? step.pass_ratio : nan});
    stable.push_back({t, static_cast<double>(step.stable_features)});
    tested += step.consistency_tested ? 1 : 0;
  }
  const double t_first = run.record.steps.front().timestamp - time_origin;
  const double t_last = run.record.steps.back().timestamp - time_origin;

  SvgPlot ratio_plot({.title = "Pass ratio of the consistency test · " + run.label,
                      .x_label = kTimeAxisLabel,
                      .y_label = "pass ratio",
                      .width = 1000,
                      .height = 300,
                      .y_min = 0.0,
                      .y_max = 1.0});
  ratio_plot.add_line("pass ratio", std::move(pass_ratio), run.colour);
  ratio_plot.add_line("reset threshold " + format_fixed(config.pass_ratio, 2),
                      {{t_first, config.pass_ratio}, {t_last, config.pass_ratio}}, "#444444",
                      LineStyle::dashed);
  add_resets(ratio_plot, run, time_origin);

  SvgPlot stable_plot({.title = "Stable features · " + run.label,
                       .x_label = kTimeAxisLabel,
                       .y_label = "stable features",
                       .width = 1000,
                       .height = 300,
                       .y_min = 0.0});
  stable_plot.add_line(
      "stable features (tracked ≥ " + std::to_string(config.min_tracked_steps) + " steps)",
      std::move(stable), run.colour);
  add_resets(stable_plot, run, time_origin);

  const std::string caption =
      "Per step: the share of stable features whose time-averaged NIS lies inside the "
      "bounds (" +
      std::string(filter::to_string(config.bounds)) +
      "); the filter is reset when it is ≤ the threshold. Tested at " + std::to_string(tested) +
      " of " + std::to_string(run.record.steps.size()) +
      " steps (a step without stable features is not tested and leaves a gap).";
  return html_figure(ratio_plot.render(), caption) +
         html_figure(stable_plot.render(),
                     "Inliers of the step tracked for at least " +
                         std::to_string(config.min_tracked_steps) +
                         " steps in the current filter process; the test's sample.");
}

std::string nis_figure(const ReportRun& run) {
  const filter::ConsistencyConfig config = consistency_config(run.record.summary);
  std::vector<double> nis;
  for (const RunStep& step : run.record.steps) {
    nis.insert(nis.end(), step.stable_nis.begin(), step.stable_nis.end());
  }
  const Histogram histogram = make_histogram(nis, 0.0, kNisPlotMax, kNisBins);
  const std::vector<double> density = histogram.density();
  std::vector<PlotRect> bars;
  for (std::size_t i = 0; i < density.size(); ++i) {
    const double x0 = histogram.lo + static_cast<double>(i) * histogram.bin_width();
    bars.push_back({x0, x0 + histogram.bin_width(), 0.0, density[i]});
  }
  std::vector<PlotPoint> curve;
  constexpr int kCurvePoints = 200;
  for (int i = 0; i <= kCurvePoints; ++i) {
    const double x = kNisPlotMax * i / kCurvePoints;
    curve.push_back({x, core::chi_square_density(x, kNisDof)});
  }
  const filter::NisBounds bounds = filter::nis_bounds(config, config.min_tracked_steps);

  SvgPlot plot({.title = "Time-averaged NIS of the stable features · " + run.label,
                .x_label = "time-averaged NIS ε̄",
                .y_label = "density",
                .width = 640,
                .height = 380,
                .x_min = 0.0,
                .x_max = kNisPlotMax,
                .y_min = 0.0});
  plot.add_bars("stable features (" + std::to_string(histogram.total()) + ")", std::move(bars),
                run.colour);
  plot.add_line("χ²(2) density", std::move(curve), kGroundTruthColour);
  plot.add_vertical_lines(
      "bounds " + format_fixed(bounds.lower, 3) + ", " + format_fixed(bounds.upper, 3),
      {bounds.lower, bounds.upper}, "#d62728");

  const double mean =
      nis.empty() ? std::numeric_limits<double>::quiet_NaN()
                  : std::accumulate(nis.begin(), nis.end(), 0.0) / static_cast<double>(nis.size());
  const auto inside = std::count_if(nis.begin(), nis.end(),
                                    [&](double v) { return v > bounds.lower && v < bounds.upper; });
  std::string caption =
      "Every stable feature at every step (" + std::to_string(nis.size()) +
      " values), as a density; mean " + format_fixed(mean, 3) + " (χ²(2): 2), " +
      format_fixed(nis.empty() ? mean : 100.0 * inside / nis.size(), 1) + " % inside the " +
      filter::to_string(config.bounds) + " bounds" +
      (config.bounds == filter::ConsistencyBounds::exact
           ? " for p = " + std::to_string(config.min_tracked_steps)
           : std::string()) +
      ". A consistent filter's one-step NIS is χ²(2); the mean over p steps is narrower "
      "(χ²(2p)/p), and inliers passed a gate of " +
      format_fixed(hii_gate(run.record.summary), 2) + ", which truncates it.";
  if (histogram.above > 0) {
    caption += ' ';
    caption += std::to_string(histogram.above);
    caption += " values above " + format_fixed(kNisPlotMax, 0);
    caption += " are off the plot (counted in the density).";
  }
  return html_figure(plot.render(), caption);
}

}  // namespace

std::string consistency_section(const ReportRuns& runs) {
  std::string html = "<section id=\"consistency\">\n<h2>Consistency test</h2>\n";
  bool any = false;
  for (const ReportRun& run : runs.runs) {
    if (ran_consistency_test(run)) {
      html += timeline_figures(run, runs.time_origin);
      any = true;
    }
  }
  if (!any) {
    html +=
        "<p class=\"note\">No step of these runs was tested: only <code>ekf-fr</code> runs the "
        "test, at the steps that have stable features.</p>\n";
  }
  return html + "</section>\n";
}

std::string nis_section(const ReportRuns& runs) {
  std::string html =
      "<section id=\"nis\">\n<h2>NIS of the stable features</h2>\n<div class=\"figures\">\n";
  bool any = false;
  for (const ReportRun& run : runs.runs) {
    if (ran_consistency_test(run)) {
      html += nis_figure(run);
      any = true;
    }
  }
  if (!any) {
    html +=
        "<p class=\"note\">No stable features were tested in these runs (only <code>ekf-fr</code> "
        "tests them).</p>\n";
  }
  return html + "</div>\n</section>\n";
}

}  // namespace ekfslam::report
