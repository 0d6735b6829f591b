#pragma once
// Writes a ToF folder (docs/formats.md) frame by frame, so that the simulator and tests
// can generate datasets that open_dataset() reads like recorded ones.
//
//   TofFolderWriter writer(dir, intrinsics, camera::RangeType::radial);
//   for (...) writer.add(frame);          // images + one frames.txt line, flushed
//   writer.write_ground_truth(truth);     // optional groundtruth.txt

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "ekfslam/io/frame.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::io {

struct TofFolderOptions {
  /// Range PNG value / range_scale = metres: 5000 stores 0.2 mm steps up to 13.1 m.
  double range_scale = 5000.0;
  /// Confidence PNG value / confidence_scale = confidence: 1000 stores 0.001 steps up to 65.5.
  double confidence_scale = 1000.0;
};

class TofFolderWriter {
 public:
  /// Creates `dir` (with its parents) and writes camera.yaml and the frames.txt header.
  /// Throws InputError when `dir` exists and is not empty, or cannot be written, and
  /// ConfigError for invalid intrinsics or scales.
  TofFolderWriter(const std::filesystem::path& dir, const camera::CameraIntrinsics& intrinsics,
                  camera::RangeType range_type, const TofFolderOptions& options = {});

  /// Writes the frame's intensity (CV_8UC1 or CV_16UC1), range (CV_32FC1 metres; 0, NaN or
  /// negative = invalid) and confidence (CV_32FC1, optional) as PNGs and appends its line to
  /// frames.txt. Frame::points is not stored. Throws InputError when an image has the wrong
  /// size or type, a value does not fit the 16-bit scale, or a file cannot be written.
  void add(const Frame& frame);

  /// Writes groundtruth.txt (TUM format, T_world_cam).
  void write_ground_truth(const Trajectory& ground_truth) const;

  /// Number of frames written so far.
  std::size_t size() const { return count_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  camera::CameraIntrinsics intrinsics_;
  TofFolderOptions options_;
  std::ofstream list_;
  std::size_t count_ = 0;
};

/// Writes a whole ToF folder at once (see TofFolderWriter).
void write_tof_folder(const std::filesystem::path& dir, const camera::CameraIntrinsics& intrinsics,
                      camera::RangeType range_type, const std::vector<Frame>& frames,
                      const std::optional<Trajectory>& ground_truth = std::nullopt,
                      const TofFolderOptions& options = {});

}  // namespace ekfslam::io
