#pragma once
// Dataset readers behind one interface, chosen by inspecting the folder.
//
// Formats (docs/formats.md describes each):
//   tum         TUM RGB-D layout: rgb.txt, depth.txt, optional groundtruth.txt
//   tof-folder  our ToF folder: frames.txt + 16-bit PNG intensity/range/confidence
//   sr4000      MESA SwissRanger ASCII .dat frames
//
// A folder may hold camera.yaml (width, height, fx, fy, cx, cy, k1, k2, p1, p2, k3,
// depth_scale, range_type: radial|z); it overrides the format's defaults.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/io/frame.hpp"
#include "ekfslam/io/trajectory.hpp"

namespace ekfslam::io {

enum class DatasetFormat { tum, tof_folder, sr4000 };

/// "tum", "tof-folder", "sr4000".
std::string to_string(DatasetFormat format);
/// Inverse of to_string(); std::nullopt for an unknown name.
std::optional<DatasetFormat> parse_dataset_format(const std::string& name);
/// Every format name, for help texts and error messages.
std::vector<std::string> dataset_format_names();

struct DatasetOptions {
  /// Forces a format instead of detecting it.
  std::optional<DatasetFormat> format;
  /// Overrides the depth scale (raw depth units per metre; TUM default 5000).
  std::optional<double> depth_scale;
};

class Dataset {
 public:
  virtual ~Dataset() = default;

  virtual DatasetFormat format() const = 0;
  virtual const std::filesystem::path& root() const = 0;
  /// Number of frames.
  virtual std::size_t size() const = 0;
  /// Timestamp of frame `index` [s] without loading it.
  virtual double timestamp(std::size_t index) const = 0;
  /// Loads frame `index`; throws InputError (naming the file) when it is missing, corrupt,
  /// or of the wrong size or type; std::out_of_range when index ≥ size().
  virtual Frame frame(std::size_t index) const = 0;
  /// The camera model shared by every frame.
  virtual const camera::PinholeCamera& camera() const = 0;
  virtual camera::RangeType range_type() const = 0;
  /// Ground truth (T_world_cam), when the dataset has one.
  virtual const std::optional<Trajectory>& ground_truth() const = 0;
  /// The file the ground truth was read from (empty without ground truth).
  virtual const std::filesystem::path& ground_truth_file() const = 0;
  /// Free-form facts about how the camera model was obtained (e.g. "fitted to sensor points,
  /// rms 2.5 px" or "camera.yaml"), printed by `ekfslam info`.
  virtual std::string camera_source() const = 0;

  /// Sequential access: the next frame, or std::nullopt after the last one.
  std::optional<Frame> next();
  /// Moves the sequential cursor to `index`.
  void seek(std::size_t index) { cursor_ = index; }

 private:
  std::size_t cursor_ = 0;
};

/// The format of the dataset in folder `root` by the files it holds (frames.txt: tof-folder;
/// rgb.txt and depth.txt: tum; *.dat frames: sr4000), without opening it; std::nullopt
/// when it holds none of them.
std::optional<DatasetFormat> detect_dataset_format(const std::filesystem::path& root);

/// Detects the format of `path` (or uses options.format) and opens it.
/// Throws InputError with a clear message for a nonexistent path, a folder of no known
/// format, missing list files, or a missing camera model (naming the file to add).
std::unique_ptr<Dataset> open_dataset(const std::filesystem::path& path,
                                      const DatasetOptions& options = {});

}  // namespace ekfslam::io
