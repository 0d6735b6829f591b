#include "ekfslam/benchmark/stress_table.hpp"

#include <cmath>
#include <vector>

#include "ekfslam/benchmark/stress_suite.hpp"
#include "ekfslam/benchmark/tables.hpp"

namespace ekfslam::benchmark {
namespace {

/// The methods whose ATE the section shows, and those whose jumps, resets and failures.
const std::vector<std::string> kAteMethods = {"vro",    "ekf",         "ekf-fr",     "cv-rgbd",
                                              "cv-icp", "cv-rgbd-icp", "cv-fast-icp"};
const std::vector<std::string> kOwnMethods = {"vro", "ekf", "ekf-fr"};

/// " 0.123 |": a value as a table cell. (Appended piece by piece: GCC 12 warns falsely about
/// `"literal" + std::string&&`, -Wrestrict.)
std::string cell(double value, int decimals) {
  std::string out = " ";
  out += format_value(value, decimals);
  out += " |";
  return out;
}

/// "- PASS text" or "- FAIL text", a line of the targets.
std::string target(bool ok, const std::string& text) {
  std::string out = ok ? "- PASS " : "- FAIL ";
  out += text;
  out += "\n";
  return out;
}

}  // namespace

std::string stress_markdown(const SuiteReport& report) {
  std::string md = "## Stress (the issue's targets)\n\n";
  md +=
      "ATE RMSE [m] mean over the runs; jumps = steps whose motion exceeds the true motion by "
      "more than 5 σ of the method's own covariance (docs/metrics.md), mean per run; resets of "
      "ekf-fr; failures = odometry failures per run. \"–\": the method did not run or reports "
      "no covariance.\n\n";
  for (const Sequence& sequence : report.sequences) {
    md += "- `" + sequence.name + "` (" + std::to_string(sequence.frames) +
          " frames): " + stress_description(sequence.name) + "\n";
  }
  md += "\n| sequence |";
  for (const std::string& m : kAteMethods) {
    md += " ATE " + m + " |";
  }
  for (const std::string& m : kOwnMethods) {
    md += " jumps " + m + " |";
  }
  md += " resets ekf-fr |";
  for (const std::string& m : kOwnMethods) {
    md += " failures " + m + " |";
  }
  md += "\n|---|";
  for (std::size_t i = 0; i < kAteMethods.size() + 2 * kOwnMethods.size() + 1; ++i) {
    md += "---|";
  }
  md += "\n";
  std::vector<std::vector<double>> ate(kAteMethods.size());
  std::string targets;
  std::size_t ratio_pass = 0, ratio_checked = 0, jumps_pass = 0, jumps_checked = 0;
  for (std::size_t s = 0; s < report.sequences.size(); ++s) {
    const Sequence& sequence = report.sequences[s];
    md += "| " + sequence.name + " |";
    for (std::size_t m = 0; m < kAteMethods.size(); ++m) {
      ate[m].push_back(mean_of(find_row(report.rows, s, kAteMethods[m]), &MethodRow::ate_rmse_m));
      md += cell(ate[m].back(), 3);
    }
    for (const std::string& m : kOwnMethods) {
      md += cell(mean_of(find_row(report.rows, s, m), &MethodRow::jumps), 1);
    }
    const MethodRow* fr = find_row(report.rows, s, "ekf-fr");
    md += cell(mean_of(fr, &MethodRow::resets), 1);
    for (const std::string& m : kOwnMethods) {
      md += cell(mean_of(find_row(report.rows, s, m), &MethodRow::failures), 1);
    }
    md += "\n";

    const double ate_vro = ate[0].back(), ate_fr = ate[2].back();
    if (std::isfinite(ate_vro) && std::isfinite(ate_fr)) {
      const bool ok = ate_fr <= kStressAteRatioTarget * ate_vro;
      ++ratio_checked;
      ratio_pass += ok ? 1 : 0;
      targets += target(ok, sequence.name + ": ekf-fr ATE " + format_value(ate_fr, 3) +
                                " m, vro's " + format_value(ate_vro, 3) + " m: ratio " +
                                format_value(ate_fr / ate_vro, 2) + " (target ≤ 1.1)");
    }
    const double jumps_fr = mean_of(fr, &MethodRow::jumps);
    if (std::isfinite(jumps_fr)) {
      const bool ok = jumps_fr == 0.0;
      ++jumps_checked;
      jumps_pass += ok ? 1 : 0;
      targets +=
          target(ok, sequence.name + ": ekf-fr jumps " + format_value(jumps_fr, 1) + " (target 0)");
    }
  }
  md += "| **average** |";
  for (const std::vector<double>& values : ate) {
    md += " **";
    md += format_value(statistic(values).mean, 3);
    md += "** |";
  }
  for (std::size_t i = 0; i < 2 * kOwnMethods.size() + 1; ++i) {
    md += " |";
  }
  md += "\n\nTargets:\n\n" + targets;

  // Suite average of ekf-fr against cv-rgbd over the sequences both have an ATE on.
  std::vector<double> fr_common, rgbd_common;
  for (std::size_t s = 0; s < report.sequences.size(); ++s) {
    if (std::isfinite(ate[2][s]) && std::isfinite(ate[3][s])) {
      fr_common.push_back(ate[2][s]);
      rgbd_common.push_back(ate[3][s]);
    }
  }
  if (!fr_common.empty()) {
    const double fr = statistic(fr_common).mean, rgbd = statistic(rgbd_common).mean;
    std::string text = "suite average over " + std::to_string(fr_common.size());
    text += " sequences: ekf-fr ATE " + format_value(fr, 3) + " m, cv-rgbd's " +
            format_value(rgbd, 3) + " m (target: ekf-fr ≤ cv-rgbd)";
    md += target(fr <= rgbd, text);
  }
  md += "\nekf-fr ATE ≤ 1.1 × vro's on ";
  md += std::to_string(ratio_pass) + " of " + std::to_string(ratio_checked) +
        " sequences; no ekf-fr jump on " + std::to_string(jumps_pass) + " of " +
        std::to_string(jumps_checked) + ".\n\n";
  return md;
}

}  // namespace ekfslam::benchmark
