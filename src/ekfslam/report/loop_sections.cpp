// The loop closure section: what became of the loop candidates of every run that closes
// loops (ekf-fr-lc's loops.jsonl), and its accepted loops.

#include <array>
#include <string>

#include "ekfslam/report/markup.hpp"
#include "ekfslam/report/report_sections.hpp"

namespace ekfslam::report {
namespace {

// The outcomes of a candidate, in the order of the table (loop/loop_closure.hpp).
constexpr std::array<const char*, 6> kOutcomes = {"accepted",        "too_few_matches", "ransac",
                                                  "too_few_inliers", "no_covariance",   "nis"};

// The frame of a step as the log numbers it, or "–" when the log has no such step.
std::string frame_of(const RunRecord& run, std::size_t step) {
  return step < run.steps.size() ? std::to_string(run.steps[step].index) : "–";
}

std::string outcome_row(const ReportRun& run) {
  std::string row = "<tr>" + cell(swatch(run.colour) + escape_xml(run.label)) +
                    cell(std::to_string(run.record.loops->size()));
  for (const char* outcome : kOutcomes) {
    std::size_t n = 0;
    for (const LoopRecord& loop : *run.record.loops) {
      n += loop.reason == outcome ? 1 : 0;
    }
    row += cell(std::to_string(n));
  }
  return row + "</tr>\n";
}

std::string accepted_rows(const ReportRun& run) {
  std::string rows;
  for (const LoopRecord& loop : *run.record.loops) {
    if (loop.accepted) {
      rows += "<tr>" + cell(swatch(run.colour) + escape_xml(run.label)) +
              cell(frame_of(run.record, loop.earlier_step)) +
              cell(frame_of(run.record, loop.later_step)) + cell(std::to_string(loop.matches)) +
              cell(std::to_string(loop.inliers)) +
              cell(format_fixed(100.0 * loop.inlier_rms_m, 1)) + cell(format_fixed(loop.nis, 2)) +
              "</tr>\n";
    }
  }
  return rows;
}

}  // namespace

std::string loop_section(const ReportRuns& runs) {
  std::string outcomes, accepted;
  for (const ReportRun& run : runs.runs) {
    if (run.record.loops) {
      outcomes += outcome_row(run);
      accepted += accepted_rows(run);
    }
  }
  std::string html = "<section id=\"loops\">\n<h2>Loop closure</h2>\n";
  if (outcomes.empty()) {
    return html +
           "<p class=\"note\">No run closes loops (ekf-fr-lc writes loops.jsonl).</p>\n"
           "</section>\n";
  }
  html += "<table>\n<thead><tr><th>run</th><th>candidates</th>";
  for (const char* outcome : kOutcomes) {
    html += "<th>" + std::string(outcome) + "</th>";
  }
  html += "</tr></thead>\n<tbody>\n" + outcomes + "</tbody>\n</table>\n";
  html +=
      "<p class=\"note\">Every loop candidate tested (loops.jsonl) by what became of it: "
      "accepted, or rejected for too few descriptor matches, no RANSAC transform, too few "
      "inliers, no bootstrap covariance, or a NIS against the graph's prediction above the "
      "gate (docs/loop_closure.md). The accepted loops are the dashed lines of the trajectory "
      "plots.</p>\n";
  if (accepted.empty()) {
    return html + "<p class=\"note\">No loop accepted.</p>\n</section>\n";
  }
  return html +
         "<table>\n<thead><tr><th>run</th><th>earlier frame</th><th>later frame</th>"
         "<th>matches</th><th>inliers</th><th>inlier RMS [cm]</th><th>NIS</th></tr></thead>\n"
         "<tbody>\n" +
         accepted + "</tbody>\n</table>\n</section>\n";
}

}  // namespace ekfslam::report
