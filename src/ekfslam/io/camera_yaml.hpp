#pragma once
// camera.yaml: the camera description any dataset folder may hold.
//
//   width, height          image size [px] (positive integers)
//   fx, fy, cx, cy         pinhole intrinsics [px] (fx, fy > 0)
//   k1, k2, p1, p2, k3     Brown–Conrady distortion (default 0)
//   depth_scale            raw depth/range units per metre (> 0)
//   range_type             radial | z
//
// Every key is optional in the file; the readers say which ones they need. Unknown keys
// and bad values are rejected with an InputError naming the key and the file.

#include <filesystem>
#include <optional>
#include <string>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::io {

struct CameraYaml {
  std::filesystem::path path;  ///< the file it was read from
  std::optional<int> width, height;
  std::optional<double> fx, fy, cx, cy;
  std::optional<double> k1, k2, p1, p2, k3;
  std::optional<double> depth_scale;
  std::optional<camera::RangeType> range_type;

  /// Whether any of fx, fy, cx, cy, k1, k2, p1, p2, k3 is given.
  bool has_intrinsics() const;
};

/// The key names camera.yaml accepts, in the order above.
const char* camera_yaml_keys();

/// Parses the text of a camera.yaml; `path` names it in messages and becomes
/// CameraYaml::path. Throws InputError (naming the file, and the key) when it is not valid
/// YAML, not a YAML map, has an unknown key or a bad value.
CameraYaml parse_camera_yaml(const std::string& text, const std::filesystem::path& path);

/// parse_camera_yaml() of a file; throws InputError naming it when it cannot be read.
CameraYaml read_camera_yaml(const std::filesystem::path& path);

/// read_camera_yaml(path) when the file exists, std::nullopt otherwise.
std::optional<CameraYaml> read_camera_yaml_if_present(const std::filesystem::path& path);

/// The intrinsics the file describes: fx, fy, cx, cy must all be present (InputError naming
/// the missing key and the file otherwise); distortion defaults to 0; width and height
/// default to the arguments. The result is validated (camera::validate).
camera::CameraIntrinsics intrinsics_from_yaml(const CameraYaml& yaml, int default_width,
                                              int default_height);

/// Writes camera.yaml with every intrinsic key, range_type, and depth_scale when given.
/// Throws InputError when the file cannot be written.
void write_camera_yaml(const std::filesystem::path& path,
                       const camera::CameraIntrinsics& intrinsics, camera::RangeType range_type,
                       std::optional<double> depth_scale = std::nullopt);

}  // namespace ekfslam::io
