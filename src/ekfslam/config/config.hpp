#pragma once
// The effective configuration of ekfslam: one section per module, each the module's own
// config struct with its defaults in the module's header. This module is the only place
// that reads or writes YAML for them; it validates once, at the boundary.
//
// YAML layout: the sections and keys of config_fields.hpp (`ekfslam config --dump` prints
// them all with their defaults); every key is optional; unknown keys are errors.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "ekfslam/io/dataset.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"

namespace ekfslam::config {

struct Config {
  io::DatasetOptions dataset;
  pipeline::MethodConfig method;
};

/// Parses YAML text; throws ConfigError naming `source_name` and the key on unknown keys,
/// wrong types and out-of-range values.
Config parse_config(const std::string& yaml_text, const std::string& source_name);

/// Reads a YAML file (see parse_config); throws ConfigError when it cannot be read.
Config load_config(const std::filesystem::path& path);

/// The configuration as YAML that parse_config() reads back to the same values.
std::string dump_config(const Config& config);

/// The configuration as a JSON object with the same sections and keys (for summary.json).
nlohmann::json config_to_json(const Config& config);

}  // namespace ekfslam::config
