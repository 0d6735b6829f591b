#include "ekfslam/io/dataset.hpp"

#include <stdexcept>
#include <system_error>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset_base.hpp"
#include "ekfslam/io/sr4000_dataset.hpp"
#include "ekfslam/io/tof_folder_dataset.hpp"
#include "ekfslam/io/tum_dataset.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

std::string known_formats_text() {
  return "tum (rgb.txt and depth.txt), tof-folder (frames.txt and camera.yaml), "
         "sr4000 (*.dat files)";
}

}  // namespace

std::optional<DatasetFormat> detect_dataset_format(const fs::path& root) {
  std::error_code ec;
  if (fs::is_regular_file(root / "frames.txt", ec)) {
    return DatasetFormat::tof_folder;
  }
  if (fs::is_regular_file(root / "rgb.txt", ec) && fs::is_regular_file(root / "depth.txt", ec)) {
    return DatasetFormat::tum;
  }
  if (!list_sr4000_files(root).empty()) {
    return DatasetFormat::sr4000;
  }
  return std::nullopt;
}

std::string to_string(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::tum:
      return "tum";
    case DatasetFormat::tof_folder:
      return "tof-folder";
    case DatasetFormat::sr4000:
      return "sr4000";
  }
  return "unknown";
}

std::optional<DatasetFormat> parse_dataset_format(const std::string& name) {
  for (const DatasetFormat format :
       {DatasetFormat::tum, DatasetFormat::tof_folder, DatasetFormat::sr4000}) {
    if (name == to_string(format)) {
      return format;
    }
  }
  return std::nullopt;
}

std::vector<std::string> dataset_format_names() {
  return {"tum", "tof-folder", "sr4000"};
}

std::optional<Frame> Dataset::next() {
  if (cursor_ >= size()) {
    return std::nullopt;
  }
  // The cursor moves past a frame that fails to load, so a caller that catches the
  // InputError and calls next() again continues with the following frame.
  const std::size_t index = cursor_++;
  return frame(index);
}

void DatasetBase::check_index(std::size_t index) const {
  if (index >= size()) {
    throw std::out_of_range("frame index " + std::to_string(index) + " out of range: '" +
                            info_.root.string() + "' has " + std::to_string(size()) + " frames");
  }
}

void read_ground_truth_if_present(const fs::path& root, DatasetInfo& info) {
  const fs::path file = root / "groundtruth.txt";
  std::error_code ec;
  if (fs::exists(file, ec)) {
    info.ground_truth = read_tum_trajectory(file);
    info.ground_truth_file = file;
  }
}

Frame DatasetBase::empty_frame(std::size_t index) const {
  check_index(index);
  Frame frame(info_.camera);
  frame.timestamp = info_.timestamps[index];
  frame.range_type = info_.range_type;
  return frame;
}

std::unique_ptr<Dataset> open_dataset(const fs::path& path, const DatasetOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw InputError("dataset '" + path.string() +
                     "' does not exist: give the folder of a dataset in one of the formats " +
                     known_formats_text());
  }
  if (!fs::is_directory(path, ec)) {
    throw InputError("dataset '" + path.string() +
                     "' is a file, not a folder: give the folder that holds the dataset (" +
                     known_formats_text() + ")");
  }
  if (options.depth_scale && !(*options.depth_scale > 0.0 && *options.depth_scale < 1e12)) {
    throw ConfigError("depth_scale override " + std::to_string(*options.depth_scale) +
                      " must be a positive number (raw units per metre)");
  }
  const std::optional<DatasetFormat> format =
      options.format ? options.format : detect_dataset_format(path);
  if (!format) {
    throw InputError("'" + path.string() + "' holds no dataset of a known format: expected " +
                     known_formats_text() + " (docs/formats.md)");
  }
  switch (*format) {
    case DatasetFormat::tum:
      return open_tum_dataset(path, options);
    case DatasetFormat::tof_folder:
      return open_tof_folder_dataset(path, options);
    case DatasetFormat::sr4000:
      return open_sr4000_dataset(path, options);
  }
  throw InputError("unknown dataset format");
}

}  // namespace ekfslam::io
