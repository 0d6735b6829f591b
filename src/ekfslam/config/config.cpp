#include "ekfslam/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "ekfslam/config/config_fields.hpp"
#include "ekfslam/core/error.hpp"

namespace ekfslam::config {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    out += (out.empty() ? "" : ", ") + n;
  }
  return out;
}

// Reads values from a YAML tree into the config, checking every key it visits and
// reporting any key that no field describes.
class YamlReader {
 public:
  YamlReader(YAML::Node root, std::string source) : source_(std::move(source)) {
    stack_.push_back({std::move(root), "", {}});
  }

  template <class Body>
  void section(const std::string& name, Body body) {
    const YAML::Node node = child(name);
    const std::string path = qualified(name);
    if (!node) {
      return;
    }
    if (!node.IsMap()) {
      fail(path, "must be a mapping of keys");
    }
    stack_.push_back({node, path, {}});
    body();
    check_unknown_keys();
    stack_.pop_back();
  }

  void number(const std::string& key, double& value, double lo, double hi) {
    if (const YAML::Node node = child(key)) {
      value = read_number(qualified(key), node, lo, hi);
    }
  }

  void optional_number(const std::string& key, std::optional<double>& value, double lo, double hi) {
    if (const YAML::Node node = child(key)) {
      if (node.IsScalar() && node.Scalar() == "auto") {
        value.reset();
      } else {
        value = read_number(qualified(key), node, lo, hi);
      }
    }
  }

  void optional_format(const std::string& key, std::optional<io::DatasetFormat>& value) {
    if (const YAML::Node node = child(key)) {
      const std::string path = qualified(key);
      if (!node.IsScalar()) {
        fail(path, "must be one of: auto, " + join(io::dataset_format_names()));
      }
      if (node.Scalar() == "auto") {
        value.reset();
        return;
      }
      value = io::parse_dataset_format(node.Scalar());
      if (!value) {
        fail(path, "must be one of: auto, " + join(io::dataset_format_names()) + " (got '" +
                       node.Scalar() + "')");
      }
    }
  }

  void finish() { check_unknown_keys(); }

 private:
  struct Level {
    YAML::Node node;
    std::string path;
    std::set<std::string> visited;
  };

  std::string qualified(const std::string& key) const {
    return stack_.back().path.empty() ? key : stack_.back().path + "." + key;
  }

  YAML::Node child(const std::string& key) {
    Level& level = stack_.back();
    level.visited.insert(key);
    return level.node[key];
  }

  void check_unknown_keys() const {
    const Level& level = stack_.back();
    for (const auto& kv : level.node) {
      const std::string key = kv.first.as<std::string>();
      if (!level.visited.count(key)) {
        std::vector<std::string> known(level.visited.begin(), level.visited.end());
        fail(qualified(key), "is not a configuration key (known here: " + join(known) + ")");
      }
    }
  }

  double read_number(const std::string& path, const YAML::Node& node, double lo, double hi) const {
    double x = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, x) || !std::isfinite(x)) {
      fail(path, "must be a number");
    }
    if (x < lo || x > hi) {
      std::ostringstream range;
      range << "must be in [" << lo << ", " << hi << "], got " << x;
      fail(path, range.str());
    }
    return x;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(source_ + ": '" + path + "' " + what);
  }

  std::string source_;
  std::vector<Level> stack_;
};

// Writes the config as YAML, in the order the fields are described.
class YamlWriter {
 public:
  YamlWriter() { out_ << YAML::BeginMap; }

  template <class Body>
  void section(const std::string& name, Body body) {
    out_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
    body();
    out_ << YAML::EndMap;
  }

  void number(const std::string& key, double& value, double, double) {
    out_ << YAML::Key << key << YAML::Value << value;
  }

  void optional_number(const std::string& key, std::optional<double>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value;
    if (value) {
      out_ << *value;
    } else {
      out_ << "auto";
    }
  }

  void optional_format(const std::string& key, std::optional<io::DatasetFormat>& value) {
    out_ << YAML::Key << key << YAML::Value << (value ? io::to_string(*value) : "auto");
  }

  std::string str() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }

 private:
  YAML::Emitter out_;
};

}  // namespace

Config parse_config(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": not valid YAML: " + e.what());
  }
  Config config;
  if (root.IsNull()) {
    return config;  // an empty file keeps every default
  }
  if (!root.IsMap()) {
    throw ConfigError(source_name + ": the configuration must be a mapping of sections");
  }
  YamlReader reader(root, source_name);
  visit_fields(reader, config);
  reader.finish();
  return config;
}

Config load_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError("cannot read configuration file '" + path.string() + "'");
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path.string());
}

std::string dump_config(const Config& config) {
  Config copy = config;  // the visitor takes fields by reference
  YamlWriter writer;
  visit_fields(writer, copy);
  return writer.str();
}

}  // namespace ekfslam::config
