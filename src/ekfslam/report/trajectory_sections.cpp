// The trajectory plots, the position error and the pose NEES over time.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/core/chi_square.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/report_sections.hpp"

namespace ekfslam::report {
namespace {

// A plane of the world frame for a 2-D view of a trajectory.
using Projection = std::function<PlotPoint(const Vec3&)>;

std::vector<PlotPoint> project(const io::Trajectory& trajectory, const Projection& to_plane) {
  std::vector<PlotPoint> points;
  points.reserve(trajectory.size());
  for (const io::StampedPose& pose : trajectory) {
    points.push_back(to_plane(pose.T_world_cam.t));
  }
  return points;
}

// A segment between the two positions of every accepted loop, broken by a non-finite point.
std::vector<PlotPoint> loop_segments(const RunRecord& run, const Projection& to_plane) {
  constexpr double kBreak = std::numeric_limits<double>::quiet_NaN();
  std::vector<PlotPoint> points;
  for (const auto& [earlier, later] : accepted_loop_positions(run)) {
    if (!points.empty()) {
      points.push_back({kBreak, kBreak});
    }
    points.push_back(to_plane(earlier));
    points.push_back(to_plane(later));
  }
  return points;
}

// Each ground truth once (runs of the same dataset share it), with its label.
std::vector<std::pair<std::string, const io::Trajectory*>> distinct_ground_truths(
    const ReportRuns& runs) {
  std::vector<std::pair<std::string, const io::Trajectory*>> out;
  std::vector<std::filesystem::path> files;
  for (const ReportRun& run : runs.runs) {
    if (!run.record.ground_truth) {
      continue;
    }
    if (std::find(files.begin(), files.end(), run.record.ground_truth_file) == files.end()) {
      files.push_back(run.record.ground_truth_file);
      out.push_back({"ground truth", &*run.record.ground_truth});
    }
  }
  if (out.size() > 1) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].first += " (" + files[i].parent_path().filename().string() + ")";
    }
  }
  return out;
}

std::string view_figure(const ReportRuns& runs, const std::string& title,
                        const std::string& x_label, const std::string& y_label,
                        const Projection& to_plane) {
  SvgPlot plot({.title = title,
                .x_label = x_label,
                .y_label = y_label,
                .width = 620,
                .height = 520,
                .equal_aspect = true});
  for (const auto& [label, gt] : distinct_ground_truths(runs)) {
    plot.add_line(label, project(*gt, to_plane), kGroundTruthColour, LineStyle::dashed);
  }
  for (const ReportRun& run : runs.runs) {
    plot.add_line(run.label, project(run.record.trajectory, to_plane), run.colour);
    if (run.record.optimized_trajectory) {
      plot.add_line(run.label + " (optimized)", project(*run.record.optimized_trajectory, to_plane),
                    kOptimizedColour);
    }
  }
  for (const ReportRun& run : runs.runs) {
    std::vector<PlotPoint> segments = loop_segments(run.record, to_plane);
    if (!segments.empty()) {
      plot.add_line("loops · " + run.label, std::move(segments), run.colour, LineStyle::dashed);
    }
  }
  std::vector<PlotPoint> starts;
  for (const ReportRun& run : runs.runs) {
    if (!run.record.trajectory.empty()) {
      starts.push_back(to_plane(run.record.trajectory.front().T_world_cam.t));
    }
  }
  plot.add_scatter("start", std::move(starts), kGroundTruthColour);
  return plot.render();
}

}  // namespace

std::string trajectory_section(const ReportRuns& runs) {
  std::string html =
      "<section id=\"trajectories\">\n<h2>Trajectories</h2>\n<div class=\"figures\">\n";
  html += html_figure(
      view_figure(runs, "Top-down view (X–Z)", "X [m]", "Z [m]",
                  [](const Vec3& p) {
                    return PlotPoint{p.x(), p.z()};
                  }),
      "Camera positions in the world frame seen from above (X right, Z forward), as "
      "estimated: each run starts at the ground-truth pose of its first frame and is not "
      "aligned. Ground truth dashed; a run's accepted loops (ekf-fr-lc) dashed in its colour, "
      "from the earlier to the later position of each, and its optimized trajectory "
      "(trajectory_optimized.txt, after the pose graph's solves) in grey.");
  html += html_figure(
      view_figure(runs, "Side view (Z–Y)", "Z [m]", "−Y [m]",
                  [](const Vec3& p) {
                    return PlotPoint{p.z(), -p.y()};
                  }),
      "The same positions seen from the side: forward Z against height −Y (the world's Y "
      "points down).");
  return html + "</div>\n</section>\n";
}

std::string error_section(const ReportRuns& runs) {
  SvgPlot plot({.title = "Position error after the ATE alignment",
                .x_label = kTimeAxisLabel,
                .y_label = "position error [m]",
                .width = 1000,
                .height = 360,
                .y_min = 0.0});
  for (const ReportRun& run : runs.runs) {
    if (!run.position_error.empty()) {
      plot.add_line(run.label, run.position_error, run.colour);
    }
  }
  return "<section id=\"error\">\n<h2>Error over time</h2>\n" +
         html_figure(plot.render(),
                     "|p<sub>gt</sub> − T p<sub>est</sub>| at every associated pose (|Δt| "
                     "&lt; " +
                         format_fixed(eval::EvalOptions{}.max_dt_s, 2) +
                         " s), with T the rigid (SE(3), no scale) least-squares alignment "
                         "of the whole run that its ATE uses; the RMSE of each line is its ATE in "
                         "the summary. Runs without ground truth have no line.") +
         "</section>\n";
}

std::string nees_section(const ReportRuns& runs) {
  constexpr double kPoseDof = 6.0;
  constexpr double kNeesFloor = 1e-2;  // the first poses, known almost exactly, stay on the plot
  SvgPlot plot({.title = "Pose NEES against the ground truth (6 dof)",
                .x_label = kTimeAxisLabel,
                .y_label = "log10 NEES",
                .width = 1000,
                .height = 360,
                .y_min = std::log10(kNeesFloor)});
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const ReportRun& run : runs.runs) {
    std::vector<PlotPoint> log_nees;
    for (const PlotPoint& p : run.pose_nees) {
      log_nees.push_back({p.x, std::log10(std::max(p.y, kNeesFloor))});
      t0 = std::min(t0, p.x);
      t1 = std::max(t1, p.x);
    }
    if (!log_nees.empty()) {
      plot.add_line(run.label, std::move(log_nees), run.colour);
    }
  }
  if (!(t1 >= t0)) {
    return "<section id=\"nees\">\n<h2>Pose NEES</h2>\n<p class=\"note\">No run has both pose "
           "covariances (pose_covariance.txt: vro, ekf, ekf-fr) and ground truth.</p>\n"
           "</section>\n";
  }
  for (const double probability : {0.025, 0.975}) {
    const double bound = std::log10(core::chi_square_quantile(probability, kPoseDof));
    plot.add_line("", {{t0, bound}, {t1, bound}}, kGroundTruthColour, LineStyle::dashed);
  }
  return "<section id=\"nees\">\n<h2>Pose NEES</h2>\n" +
         html_figure(plot.render(),
                     "e<sup>T</sup> Σ<sup>−1</sup> e of every pose with a covariance against "
                     "the ground truth, e = [position error; rotation error] (docs/metrics.md), "
                     "Σ the covariance the method reports; the dashed lines are the 95 % bounds "
                     "of χ²(6) (1.24 and 14.4). Above them the method claims more than it "
                     "knows; below them it is cautious. No alignment: the runs start at the "
                     "ground-truth pose.") +
         "</section>\n";
}

}  // namespace ekfslam::report
