#include "ekfslam/io/camera_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <string>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace {

[[noreturn]] void fail_key(const std::filesystem::path& path, const std::string& key,
                           const std::string& what) {
  throw InputError(path.string() + ": key '" + key + "': " + what);
}

double scalar_number(const std::filesystem::path& path, const std::string& key,
                     const YAML::Node& value) {
  if (!value.IsScalar()) {
    fail_key(path, key, "expected a number");
  }
  const auto number = parse_double(trim(value.Scalar()));
  if (!number || !std::isfinite(*number)) {
    fail_key(path, key, "'" + value.Scalar() + "' is not a finite number");
  }
  return *number;
}

int positive_int(const std::filesystem::path& path, const std::string& key,
                 const YAML::Node& value) {
  const double number = scalar_number(path, key, value);
  if (number < 1.0 || number > 1e6 || number != std::floor(number)) {
    fail_key(path, key, "'" + value.Scalar() + "' is not a positive integer");
  }
  return static_cast<int>(number);
}

double positive_number(const std::filesystem::path& path, const std::string& key,
                       const YAML::Node& value) {
  const double number = scalar_number(path, key, value);
  if (!(number > 0.0)) {
    fail_key(path, key, "'" + value.Scalar() + "' must be positive");
  }
  return number;
}

void set_key(CameraYaml& yaml, const std::string& key, const YAML::Node& value) {
  const auto& path = yaml.path;
  std::optional<double>* distortion[] = {&yaml.k1, &yaml.k2, &yaml.p1, &yaml.p2, &yaml.k3};
  static constexpr const char* kDistortionNames[] = {"k1", "k2", "p1", "p2", "k3"};
  if (key == "width") {
    yaml.width = positive_int(path, key, value);
  } else if (key == "height") {
    yaml.height = positive_int(path, key, value);
  } else if (key == "fx") {
    yaml.fx = positive_number(path, key, value);
  } else if (key == "fy") {
    yaml.fy = positive_number(path, key, value);
  } else if (key == "cx") {
    yaml.cx = scalar_number(path, key, value);
  } else if (key == "cy") {
    yaml.cy = scalar_number(path, key, value);
  } else if (key == "depth_scale") {
    yaml.depth_scale = positive_number(path, key, value);
  } else if (key == "range_type") {
    const std::string name = value.IsScalar() ? value.Scalar() : std::string();
    if (name == "radial") {
      yaml.range_type = camera::RangeType::radial;
    } else if (name == "z") {
      yaml.range_type = camera::RangeType::z_depth;
    } else {
      fail_key(path, key, "'" + name + "' is not one of: radial, z");
    }
  } else {
    for (std::size_t i = 0; i < 5; ++i) {
      if (key == kDistortionNames[i]) {
        *distortion[i] = scalar_number(path, key, value);
        return;
      }
    }
    fail_key(path, key, std::string("unknown key; the known keys are ") + camera_yaml_keys());
  }
}

}  // namespace

bool CameraYaml::has_intrinsics() const {
  return fx || fy || cx || cy || k1 || k2 || p1 || p2 || k3;
}

const char* camera_yaml_keys() {
  return "width, height, fx, fy, cx, cy, k1, k2, p1, p2, k3, depth_scale, range_type "
         "(radial|z)";
}

CameraYaml parse_camera_yaml(const std::string& text, const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML (" +
                     e.msg + ")");
  }
  CameraYaml yaml;
  yaml.path = path;
  if (root.IsNull()) {
    return yaml;
  }
  if (!root.IsMap()) {
    throw InputError(path.string() + ": expected a YAML map of keys (" +
                     std::string(camera_yaml_keys()) + ")");
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("?");
    set_key(yaml, key, entry.second);
  }
  return yaml;
}

CameraYaml read_camera_yaml(const std::filesystem::path& path) {
  const std::optional<std::string> text = read_file_text(path);
  if (!text) {
    throw InputError("cannot open '" + path.string() + "': check that it is a readable file");
  }
  return parse_camera_yaml(*text, path);
}

std::optional<CameraYaml> read_camera_yaml_if_present(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return std::nullopt;
  }
  return read_camera_yaml(path);
}

camera::CameraIntrinsics intrinsics_from_yaml(const CameraYaml& yaml, int default_width,
                                              int default_height) {
  const std::pair<const char*, const std::optional<double>*> required[] = {
      {"fx", &yaml.fx}, {"fy", &yaml.fy}, {"cx", &yaml.cx}, {"cy", &yaml.cy}};
  for (const auto& [name, value] : required) {
    if (!*value) {
      throw InputError(yaml.path.string() + ": key '" + name +
                       "' is missing; a camera model needs fx, fy, cx, cy (and optionally " +
                       "width, height, k1, k2, p1, p2, k3)");
    }
  }
  camera::CameraIntrinsics intrinsics;
  intrinsics.width = yaml.width.value_or(default_width);
  intrinsics.height = yaml.height.value_or(default_height);
  intrinsics.fx = *yaml.fx;
  intrinsics.fy = *yaml.fy;
  intrinsics.cx = *yaml.cx;
  intrinsics.cy = *yaml.cy;
  intrinsics.k1 = yaml.k1.value_or(0.0);
  intrinsics.k2 = yaml.k2.value_or(0.0);
  intrinsics.p1 = yaml.p1.value_or(0.0);
  intrinsics.p2 = yaml.p2.value_or(0.0);
  intrinsics.k3 = yaml.k3.value_or(0.0);
  try {
    camera::validate(intrinsics);
  } catch (const Error& e) {
    throw InputError(yaml.path.string() + ": " + e.what());
  }
  return intrinsics;
}

void write_camera_yaml(const std::filesystem::path& path,
                       const camera::CameraIntrinsics& intrinsics, camera::RangeType range_type,
                       std::optional<double> depth_scale) {
  write_text_file(path, "camera file", [&](std::ostream& out) {
    out << "# camera model (ekfslam camera.yaml; docs/formats.md)\n"
        << "width: " << intrinsics.width << "\n"
        << "height: " << intrinsics.height << "\n"
        << "fx: " << format_double(intrinsics.fx) << "\n"
        << "fy: " << format_double(intrinsics.fy) << "\n"
        << "cx: " << format_double(intrinsics.cx) << "\n"
        << "cy: " << format_double(intrinsics.cy) << "\n"
        << "k1: " << format_double(intrinsics.k1) << "\n"
        << "k2: " << format_double(intrinsics.k2) << "\n"
        << "p1: " << format_double(intrinsics.p1) << "\n"
        << "p2: " << format_double(intrinsics.p2) << "\n"
        << "k3: " << format_double(intrinsics.k3) << "\n";
    if (depth_scale) {
      out << "depth_scale: " << format_double(*depth_scale) << "\n";
    }
    out << "range_type: " << (range_type == camera::RangeType::radial ? "radial" : "z") << "\n";
  });
}

}  // namespace ekfslam::io
