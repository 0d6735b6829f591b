// ekfslam — EKF-SLAM with a filter consistency test for 3-D cameras.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/process_memory.hpp"

int main(int argc, char** argv) {
  ekfslam::core::retain_freed_memory();

  CLI::App app{
      "ekfslam: 6-DOF pose and map from a 3-D camera (ToF or RGB-D) by EKF-SLAM with a filter "
      "consistency test and reset."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ekfslam 0.1.0");
  app.footer(
      "run, simulate, benchmark and consistency draw a live progress line on stderr (frames or "
      "runs done of total, rate, time left) when stderr is a terminal; never into a pipe or a "
      "file, and not with --quiet. stdout is the same either way.");

  const std::vector<ekfslam::app::Subcommand> commands = {
      ekfslam::app::add_info_command(app),        ekfslam::app::add_run_command(app),
      ekfslam::app::add_eval_command(app),        ekfslam::app::add_report_command(app),
      ekfslam::app::add_plot_command(app),        ekfslam::app::add_config_command(app),
      ekfslam::app::add_simulate_command(app),    ekfslam::app::add_benchmark_command(app),
      ekfslam::app::add_consistency_command(app),
  };

  // CLI11 would only say "A subcommand is required" for a misspelt one: name it.
  const auto is_subcommand = [&](const std::string& name) {
    for (const auto& command : commands) {
      if (command.cli->get_name() == name) {
        return true;
      }
    }
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_subcommand(argv[1])) {
    std::cerr << "ekfslam: error: unknown subcommand '" << argv[1] << "' (run ekfslam --help)\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    for (const auto& command : commands) {
      if (command.cli->parsed()) {
        return command.run();
      }
    }
  } catch (const ekfslam::Error& e) {
    std::cerr << "ekfslam: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ekfslam: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
