#pragma once
// The TUM RGB-D layout: rgb.txt, depth.txt, optional associations.txt and groundtruth.txt,
// optional camera.yaml (docs/formats.md).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/io/dataset.hpp"
#include "ekfslam/io/tum_lists.hpp"

namespace ekfslam::io {

/// Raw depth units per metre of the TUM benchmark's depth PNGs.
inline constexpr double kTumDepthScale = 5000.0;
/// Colour and depth images further apart in time than this are not paired [s].
inline constexpr double kTumMaxTimeDifference = 0.02;

struct PublishedIntrinsics {
  std::string name;  ///< "freiburg1", "freiburg2", "freiburg3"
  camera::CameraIntrinsics intrinsics;
};

/// The TUM benchmark's published colour intrinsics for a folder whose name contains
/// freiburg1, freiburg2 or freiburg3; std::nullopt otherwise.
std::optional<PublishedIntrinsics> tum_published_intrinsics(const std::string& folder_name);

/// The frames of a TUM folder: associations.txt when it has one, else rgb.txt and depth.txt
/// paired by timestamp (within kTumMaxTimeDifference). Throws InputError when a list is
/// missing or malformed, or no frame pairs up.
std::vector<ImagePair> read_tum_pairs(const std::filesystem::path& root);

/// Opens a TUM RGB-D folder (open_dataset() has checked that it is a folder).
std::unique_ptr<Dataset> open_tum_dataset(const std::filesystem::path& root,
                                          const DatasetOptions& options);

}  // namespace ekfslam::io
