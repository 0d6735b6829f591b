#pragma once
// The parts every dataset reader shares: the facts fixed at opening (format, root, camera
// model, timestamps, ground truth) and index checking. Readers derive from DatasetBase and
// implement frame().

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ekfslam/io/dataset.hpp"

namespace ekfslam::io {

struct DatasetInfo {
  DatasetFormat format = DatasetFormat::tum;
  std::filesystem::path root;
  camera::PinholeCamera camera;
  camera::RangeType range_type = camera::RangeType::z_depth;
  std::optional<Trajectory> ground_truth;
  std::filesystem::path ground_truth_file;  ///< empty without ground truth
  std::string camera_source;
  std::vector<double> timestamps;  ///< one per frame [s]
};

/// Reads `root`/groundtruth.txt into info.ground_truth (and its path into
/// info.ground_truth_file) when the file exists; every format keeps its ground truth there.
/// Throws InputError when it exists but cannot be parsed.
void read_ground_truth_if_present(const std::filesystem::path& root, DatasetInfo& info);

class DatasetBase : public Dataset {
 public:
  explicit DatasetBase(DatasetInfo info) : info_(std::move(info)) {}

  DatasetFormat format() const override { return info_.format; }
  const std::filesystem::path& root() const override { return info_.root; }
  std::size_t size() const override { return info_.timestamps.size(); }
  double timestamp(std::size_t index) const override {
    check_index(index);
    return info_.timestamps[index];
  }
  const camera::PinholeCamera& camera() const override { return info_.camera; }
  camera::RangeType range_type() const override { return info_.range_type; }
  const std::optional<Trajectory>& ground_truth() const override { return info_.ground_truth; }
  const std::filesystem::path& ground_truth_file() const override {
    return info_.ground_truth_file;
  }
  std::string camera_source() const override { return info_.camera_source; }

 protected:
  /// Throws std::out_of_range when index ≥ size().
  void check_index(std::size_t index) const;
  /// A frame with its camera, timestamp and range type set (images still empty).
  Frame empty_frame(std::size_t index) const;
  const DatasetInfo& info() const { return info_; }

 private:
  DatasetInfo info_;
};

}  // namespace ekfslam::io
