#include "ekfslam/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include "ekfslam/config/config_fields.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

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

  template <class T>
  void integer(const std::string& key, T& value, T lo, T hi) {
    if (const YAML::Node node = child(key)) {
      const std::string path = qualified(key);
      long long x = 0;
      if (!node.IsScalar() || !YAML::convert<long long>::decode(node, x)) {
        fail(path, "must be an integer");
      }
      if (x < static_cast<long long>(lo) || x > static_cast<long long>(hi)) {
        fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       std::to_string(x));
      }
      value = static_cast<T>(x);
    }
  }

  void flag(const std::string& key, bool& value) {
    if (const YAML::Node node = child(key)) {
      if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
        fail(qualified(key), "must be true or false");
      }
    }
  }

  template <class E>
  void choice(const std::string& key, E& value, const ChoiceNames<E>& names) {
    if (const YAML::Node node = child(key)) {
      std::vector<std::string> known;
      for (const auto& [name, e] : names) {
        known.emplace_back(name);
        if (node.IsScalar() && node.Scalar() == name) {
          value = e;
          return;
        }
      }
      fail(qualified(key), "must be one of: " + join(known) +
                               (node.IsScalar() ? " (got '" + node.Scalar() + "')" : ""));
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
    const std::vector<std::string> known(level.visited.begin(), level.visited.end());
    for (const auto& kv : level.node) {
      if (!kv.first.IsScalar()) {  // e.g. `? [a, b]`: a list or mapping used as a key
        fail(level.path.empty() ? "(top level)" : level.path,
             "has a key that is not a plain name (known here: " + join(known) + ")");
      }
      const std::string& key = kv.first.Scalar();
      if (!level.visited.count(key)) {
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

// Writes the config as a JSON tree, in the order the fields are described.
class JsonWriter {
 public:
  template <class Body>
  void section(const std::string& name, Body body) {
    nlohmann::ordered_json* parent = current_;
    nlohmann::ordered_json& child = (*parent)[name] = nlohmann::ordered_json::object();
    current_ = &child;
    body();
    current_ = parent;
  }
  void number(const std::string& key, double& value, double, double) { (*current_)[key] = value; }
  template <class T>
  void integer(const std::string& key, T& value, T, T) {
    (*current_)[key] = value;
  }
  void flag(const std::string& key, bool& value) { (*current_)[key] = value; }
  template <class E>
  void choice(const std::string& key, E& value, const ChoiceNames<E>& names) {
    for (const auto& [name, e] : names) {
      if (e == value) {
        (*current_)[key] = name;
      }
    }
  }
  void optional_number(const std::string& key, std::optional<double>& value, double, double) {
    (*current_)[key] = value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json("auto");
  }
  void optional_format(const std::string& key, std::optional<io::DatasetFormat>& value) {
    (*current_)[key] = value ? io::to_string(*value) : "auto";
  }

  nlohmann::ordered_json take() { return std::move(root_); }

 private:
  nlohmann::ordered_json root_ = nlohmann::ordered_json::object();
  nlohmann::ordered_json* current_ = &root_;
};

nlohmann::ordered_json to_ordered_json(const Config& config) {
  Config copy = config;  // the visitor takes fields by reference
  JsonWriter writer;
  visit_fields(writer, copy);
  return writer.take();
}

// Shortest text that reads back to the same double ("0.04", not "0.040000000000000001").
std::string shortest(double x) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  std::string text(buffer.data(), end);
  if (text.find_first_of(".eEn") == std::string::npos) {
    text += ".0";  // keep it a floating-point number for the reader
  }
  return text;
}

void emit_yaml(YAML::Emitter& out, const nlohmann::ordered_json& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [key, value] : j.items()) {
      out << YAML::Key << key << YAML::Value;
      emit_yaml(out, value);
    }
    out << YAML::EndMap;
  } else if (j.is_boolean()) {
    out << (j.get<bool>() ? "true" : "false");
  } else if (j.is_number_float()) {
    out << shortest(j.get<double>());
  } else if (j.is_number()) {
    out << j.dump();
  } else {
    out << j.get<std::string>();
  }
}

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
  const std::optional<std::string> text = io::read_file_text(path);
  if (!text) {
    throw ConfigError("cannot read configuration file '" + path.string() +
                      "': check that it exists and is readable");
  }
  return parse_config(*text, path.string());
}

std::string dump_config(const Config& config) {
  YAML::Emitter out;
  emit_yaml(out, to_ordered_json(config));
  return std::string(out.c_str()) + "\n";
}

nlohmann::json config_to_json(const Config& config) {
  return nlohmann::json::parse(to_ordered_json(config).dump());
}

}  // namespace ekfslam::config
