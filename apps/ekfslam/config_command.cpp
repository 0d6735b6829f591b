// `ekfslam config --dump [--config FILE]`: the effective configuration as YAML.

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ekfslam/config/config.hpp"

namespace ekfslam::app {
namespace {

struct ConfigOptions {
  std::string config_file;
  bool dump = false;
};

int run_config(const ConfigOptions& opt) {
  config::Config cfg;
  if (!opt.config_file.empty()) {
    cfg = config::load_config(opt.config_file);
  }
  std::cout << config::dump_config(cfg);
  return 0;
}

}  // namespace

Subcommand add_config_command(CLI::App& app) {
  auto opt = std::make_shared<ConfigOptions>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Show the effective configuration (defaults, or a file checked and completed)");
  cmd->add_flag("--dump", opt->dump, "Print the effective configuration as YAML")->required();
  cmd->add_option("--config", opt->config_file, "YAML configuration file to check and complete")
      ->check(CLI::ExistingFile);
  return {cmd, [opt] { return run_config(*opt); }};
}

}  // namespace ekfslam::app
