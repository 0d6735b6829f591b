// `ekfslam report RUN_DIR... --out report.html [--gt FILE] [--title T]`: one self-contained
// HTML report (inline SVG) of the runs that `ekfslam run --out` wrote.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ekfslam/report/html_report.hpp"

namespace ekfslam::app {
namespace {

struct ReportCommandOptions {
  std::vector<std::string> run_dirs;
  std::string out;
  std::string gt_file;
  std::string title = "ekfslam report";
};

int run_report(const ReportCommandOptions& opt) {
  report::ReportOptions options;
  options.title = opt.title;
  if (!opt.gt_file.empty()) {
    options.ground_truth_file = opt.gt_file;
  }
  const std::vector<std::filesystem::path> dirs(opt.run_dirs.begin(), opt.run_dirs.end());
  report::write_report(dirs, opt.out, options);
  std::printf("wrote %s (%zu run%s)\n", opt.out.c_str(), dirs.size(), dirs.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace

Subcommand add_report_command(CLI::App& app) {
  auto opt = std::make_shared<ReportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML report of runs: summary table, trajectories, error over time, "
      "consistency timeline, NIS histogram, timing (inline SVG, no network)");
  cmd->add_option("run_dirs", opt->run_dirs, "Run folders written by `ekfslam run --out`")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", opt->out, "The HTML file to write")->required();
  cmd->add_option("--gt", opt->gt_file,
                  "Ground truth (TUM) for every run, instead of the one summary.json names")
      ->check(CLI::ExistingFile);
  cmd->add_option("--title", opt->title, "Title of the report")->capture_default_str();
  return {cmd, [opt] { return run_report(*opt); }};
}

}  // namespace ekfslam::app
