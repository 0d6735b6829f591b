// The summary table and the timing section of the report.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/report_sections.hpp"

namespace ekfslam::report {
namespace {

// The stages' colours (ColorBrewer Set3): distinct from the runs' palette, so that a stage
// is not mistaken for a run.
std::string stage_colour(std::size_t index) {
  static constexpr std::array<const char*, 12> kSet3 = {"#8dd3c7", "#ffffb3", "#bebada", "#fb8072",
                                                        "#80b1d3", "#fdb462", "#b3de69", "#fccde5",
                                                        "#d9d9d9", "#bc80bd", "#ccebc5", "#ffed6f"};
  return kSet3[index % kSet3.size()];
}

double json_number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>()
                                          : std::numeric_limits<double>::quiet_NaN();
}

std::string count_cell(const nlohmann::json& summary, const char* key) {
  return cell(format_fixed(json_number(summary, key), 0));
}

// The stages of every run's ms_per_stage, in first-seen order.
std::vector<std::string> stage_names(const ReportRuns& runs) {
  std::vector<std::string> names;
  for (const ReportRun& run : runs.runs) {
    const auto it = run.record.summary.find("ms_per_stage");
    if (it == run.record.summary.end() || !it->is_object()) {
      continue;
    }
    for (const auto& [stage, ms] : it->items()) {
      if (std::find(names.begin(), names.end(), stage) == names.end()) {
        names.push_back(stage);
      }
    }
  }
  return names;
}

double stage_ms(const ReportRun& run, const std::string& stage) {
  const auto it = run.record.summary.find("ms_per_stage");
  return it != run.record.summary.end() && it->is_object()
             ? json_number(*it, stage.c_str())
             : std::numeric_limits<double>::quiet_NaN();
}

std::string stage_bars_figure(const ReportRuns& runs, const std::vector<std::string>& stages) {
  SvgPlot plot({.title = "Mean time per frame, by stage",
                .x_label = "run",
                .y_label = "time [ms]",
                .width = 640,
                .height = 360,
                .y_min = 0.0});
  std::vector<std::pair<double, std::string>> categories;
  std::vector<double> stacked(runs.runs.size(), 0.0);
  for (std::size_t i = 0; i < runs.runs.size(); ++i) {
    categories.push_back({static_cast<double>(i), runs.runs[i].label});
  }
  for (std::size_t s = 0; s < stages.size(); ++s) {
    std::vector<PlotRect> bars;
    for (std::size_t i = 0; i < runs.runs.size(); ++i) {
      const double ms = stage_ms(runs.runs[i], stages[s]);
      if (std::isfinite(ms) && ms > 0.0) {
        const double x = static_cast<double>(i);
        bars.push_back({x - 0.35, x + 0.35, stacked[i], stacked[i] + ms});
        stacked[i] += ms;
      }
    }
    plot.add_bars(stages[s], std::move(bars), stage_colour(s));
  }
  plot.set_x_categories(std::move(categories));
  return html_figure(plot.render(),
                     "Mean time of each stage per processed frame (summary.json "
                     "<code>ms_per_stage</code>), stacked; reading the frame from disk is not "
                     "included.");
}

std::string frame_time_figure(const ReportRuns& runs) {
  SvgPlot plot(
      {.title = "Time per frame", .x_label = kTimeAxisLabel, .y_label = "time [ms]", .y_min = 0.0});
  for (const ReportRun& run : runs.runs) {
    std::vector<PlotPoint> points;
    points.reserve(run.record.steps.size());
    for (const RunStep& step : run.record.steps) {
      points.push_back({step.timestamp - runs.time_origin, step.ms_total});
    }
    plot.add_line(run.label, std::move(points), run.colour);
  }
  return html_figure(plot.render(),
                     "Time of each frame's step (log.jsonl <code>ms_total</code>), without "
                     "reading the frame.");
}

}  // namespace

std::string summary_section(const ReportRuns& runs) {
  std::string html =
      "<section id=\"summary\">\n<h2>Summary</h2>\n<table>\n<thead><tr><th>run</th>"
      "<th>method</th><th>frames</th><th>VRO failures</th><th>repeated "
      "frames</th><th>resets</th><th>mean map "
      "size</th><th>ATE RMSE [m]</th><th>RPE [m/s]</th><th>RPE [deg/s]</th><th>EPEN "
      "[%]</th><th>ms/frame</th><th>seed</th><th>dataset</th></tr></thead>\n<tbody>\n";
  std::string notes;
  for (const ReportRun& run : runs.runs) {
    const nlohmann::json& s = run.record.summary;
    html += "<tr>" + cell(swatch(run.colour) + escape_xml(run.record.name)) +
            cell(escape_xml(run.record.method)) + count_cell(s, "steps") +
            count_cell(s, "vro_failures") + count_cell(s, "repeated_frames") +
            count_cell(s, "resets") + cell(format_fixed(json_number(s, "mean_map_size"), 1));
    if (run.metrics) {
      const eval::TrajectoryMetrics& m = *run.metrics;
      html += cell(format_fixed(m.ate_rmse_m, 4)) +
              cell(format_fixed(m.rpe_trans_rmse_m_per_s, 4)) +
              cell(format_fixed(m.rpe_rot_rmse_deg_per_s, 2)) + cell(format_fixed(m.epen_pct, 2));
    } else {
      html += cell("–") + cell("–") + cell("–") +
              cell(run.loop ? format_fixed(run.loop->loop_epen_pct, 2) + " (loop)" : "–");
    }
    html += cell(format_fixed(json_number(s, "ms_per_frame"), 1)) + count_cell(s, "seed") +
            cell("<code>" + escape_xml(s.value("dataset", std::string("?"))) + "</code>") +
            "</tr>\n";
    for (const std::string& note : run.notes) {
      notes += "<li>" + escape_xml(run.record.name) + ": " + escape_xml(note) + "</li>\n";
    }
  }
  html +=
      "</tbody>\n</table>\n<p class=\"note\">ATE: RMSE of the position error after the rigid "
      "(SE(3), no scale) alignment; RPE: RMSE over 1 s; EPEN: endpoint error in % of the "
      "ground-truth path length (docs/metrics.md). Without ground truth, EPEN is the paper's "
      "loop EPEN of the estimate alone (“loop”). Frames: processed frames.</p>\n";
  if (!notes.empty()) {
    html += "<ul class=\"notes\">\n" + notes + "</ul>\n";
  }
  return html + "</section>\n";
}

std::string timing_section(const ReportRuns& runs) {
  const std::vector<std::string> stages = stage_names(runs);
  std::string html = "<section id=\"timing\">\n<h2>Timing</h2>\n<div class=\"figures\">\n";
  html += stage_bars_figure(runs, stages) + frame_time_figure(runs) + "</div>\n";
  html += "<table>\n<thead><tr><th>stage [ms/frame]</th>";
  for (const ReportRun& run : runs.runs) {
    html += "<th>" + swatch(run.colour) + escape_xml(run.label) + "</th>";
  }
  html += "</tr></thead>\n<tbody>\n";
  const auto row = [&](const std::string& name, const auto& value_of) {
    html += "<tr><td>" + name + "</td>";
    for (const ReportRun& run : runs.runs) {
      html += cell(format_fixed(value_of(run), 2));
    }
    html += "</tr>\n";
  };
  for (const std::string& stage : stages) {
    row("<code>" + escape_xml(stage) + "</code>",
        [&](const ReportRun& run) { return stage_ms(run, stage); });
  }
  row("<b>total</b>",
      [](const ReportRun& run) { return json_number(run.record.summary, "ms_per_frame"); });
  row("reading the frame",
      [](const ReportRun& run) { return json_number(run.record.summary, "load_ms_per_frame"); });
  return html + "</tbody>\n</table>\n</section>\n";
}

}  // namespace ekfslam::report
