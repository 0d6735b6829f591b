#pragma once
// The HTML report of one or more runs (`ekfslam report`): one self-contained file with the
// summary table, trajectories (with the accepted loops), error over time, the consistency
// timeline, the NIS histogram, the loop closure's candidates and the timing, the figures as
// inline SVG. No network access, no script libraries:
// a Content-Security-Policy forbids every external resource, and one inline script only
// marks the page (data-page-errors on <html>) if anything fails, for the browser test.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ekfslam::report {

struct ReportOptions {
  std::string title = "ekfslam report";
  /// The ground truth of every run instead of the one each summary.json names.
  std::optional<std::filesystem::path> ground_truth_file{};
};

/// The report's HTML for the run folders `run_dirs` (what `ekfslam run --out` wrote), in
/// that order. Throws InputError naming the folder or file when one cannot be read, and
/// when `run_dirs` is empty.
std::string build_report(const std::vector<std::filesystem::path>& run_dirs,
                         const ReportOptions& options = {});

/// build_report() written to `out_file` (its folder is created). Throws InputError when it
/// cannot be written.
void write_report(const std::vector<std::filesystem::path>& run_dirs,
                  const std::filesystem::path& out_file, const ReportOptions& options = {});

}  // namespace ekfslam::report
