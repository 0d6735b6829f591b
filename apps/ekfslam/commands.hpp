#pragma once
// The subcommands of the `ekfslam` command line. Each registers itself and its options on
// the app and returns the function that runs it once the command line is parsed.

#include <CLI/CLI.hpp>
#include <functional>

namespace ekfslam::app {

struct Subcommand {
  CLI::App* cli = nullptr;   ///< the parsed subcommand
  std::function<int()> run;  ///< runs it; returns the exit code
};

Subcommand add_info_command(CLI::App& app);
Subcommand add_config_command(CLI::App& app);
Subcommand add_eval_command(CLI::App& app);
Subcommand add_run_command(CLI::App& app);
Subcommand add_simulate_command(CLI::App& app);
Subcommand add_benchmark_command(CLI::App& app);
Subcommand add_report_command(CLI::App& app);
Subcommand add_plot_command(CLI::App& app);
Subcommand add_consistency_command(CLI::App& app);

}  // namespace ekfslam::app
