#pragma once
// The effective configuration of ekfslam: one section per module, each the module's own
// config struct with its defaults in the module's header. This module is the only place
// that reads or writes YAML for them; it validates once, at the boundary.
//
// YAML layout (every key optional; unknown keys are errors):
//   dataset:
//     format: auto          # auto | tum | tof-folder | sr4000
//     depth_scale: auto     # auto (format default / camera.yaml) or raw units per metre

#include <filesystem>
#include <string>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::config {

struct Config {
  io::DatasetOptions dataset;
};

/// Parses YAML text; throws ConfigError naming `source_name` and the key on unknown keys,
/// wrong types and out-of-range values.
Config parse_config(const std::string& yaml_text, const std::string& source_name);

/// Reads a YAML file (see parse_config); throws ConfigError when it cannot be read.
Config load_config(const std::filesystem::path& path);

/// The configuration as YAML that parse_config() reads back to the same values.
std::string dump_config(const Config& config);

}  // namespace ekfslam::config
