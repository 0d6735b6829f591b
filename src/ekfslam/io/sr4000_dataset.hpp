#pragma once
// A folder of MESA SwissRanger SR4000 ASCII .dat frames (sr4000_dat.hpp), sorted by name.
// Range is the z coordinate (camera::RangeType::z_depth; radial when camera.yaml says
// range_type: radial) and Frame::points holds the sensor's own points (−x, −y, z).
// Without camera.yaml the camera model is fitted to the first frame's points (camera_fit.hpp).

#include <filesystem>
#include <memory>
#include <vector>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::io {

/// Frame period assumed when the .dat files carry no usable time stamps [s].
inline constexpr double kSr4000FallbackFramePeriod = 1.0 / 30.0;

/// The *.dat files of a folder, sorted by name (empty when there are none or no folder).
std::vector<std::filesystem::path> list_sr4000_files(const std::filesystem::path& root);

/// Opens a folder of .dat frames (open_dataset() has checked that it is a folder).
std::unique_ptr<Dataset> open_sr4000_dataset(const std::filesystem::path& root,
                                             const DatasetOptions& options);

}  // namespace ekfslam::io
