#include "ekfslam/io/tof_folder_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "ekfslam/io/image_loading.hpp"
#include "ekfslam/io/text_fields.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

/// Metres (or confidence) → 16-bit PNG values; invalid (≤ 0, NaN) → 0. A value that would
/// reach 65535 (reserved: invalid) throws, naming `what`.
cv::Mat to_raw16(const cv::Mat& values, double scale, const std::string& what) {
  cv::Mat raw(values.size(), CV_16UC1);
  for (int r = 0; r < values.rows; ++r) {
    const auto* in = values.ptr<float>(r);
    auto* out = raw.ptr<std::uint16_t>(r);
    for (int c = 0; c < values.cols; ++c) {
      const double v = in[c];
      if (!(v > 0.0)) {  // also NaN
        out[c] = 0;
        continue;
      }
      const double scaled = std::round(v * scale);
      if (!(scaled < 65535.0)) {
        throw InputError(what + ": value " + format_double(v) + " at pixel (" + std::to_string(c) +
                         ", " + std::to_string(r) + ") does not fit a 16-bit PNG at scale " +
                         format_double(scale) + " (max " + format_double(65534.0 / scale) +
                         "): lower the scale");
      }
      out[c] = static_cast<std::uint16_t>(std::max(scaled, 1.0));
    }
  }
  return raw;
}

void write_png(const fs::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    throw InputError("cannot write image '" + path.string() + "'");
  }
}

void check_image(const cv::Mat& image, const camera::CameraIntrinsics& intrinsics,
                 const std::string& what) {
  if (image.cols != intrinsics.width || image.rows != intrinsics.height) {
    throw InputError("TofFolderWriter: " + what + " is " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + ", the camera is " +
                     std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
  }
}

}  // namespace

TofFolderWriter::TofFolderWriter(const fs::path& dir, const camera::CameraIntrinsics& intrinsics,
                                 camera::RangeType range_type, const TofFolderOptions& options)
    : dir_(dir), intrinsics_(intrinsics), options_(options) {
  try {
    camera::validate(intrinsics);
  } catch (const Error& e) {
    throw ConfigError(std::string("TofFolderWriter: ") + e.what());
  }
  if (!(options.range_scale > 0.0) || !(options.confidence_scale > 0.0)) {
    throw ConfigError("TofFolderWriter: range_scale and confidence_scale must be positive");
  }
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    throw InputError("cannot write a tof-folder dataset to '" + dir.string() +
                     "': it exists and is not an empty folder; remove it or choose another");
  }
  for (const char* sub : {"intensity", "range", "confidence"}) {
    fs::create_directories(dir / sub, ec);
    if (ec) {
      throw InputError("cannot create folder '" + (dir / sub).string() + "': " + ec.message());
    }
  }
  write_camera_yaml(dir / "camera.yaml", intrinsics, range_type);
  list_.open(dir / "frames.txt");
  list_ << "# ekfslam tof-folder (docs/formats.md)\n"
        << "# range_scale " << format_double(options.range_scale) << "\n"
        << "# confidence_scale " << format_double(options.confidence_scale) << "\n"
        << "# timestamp intensity range confidence\n";
  list_.flush();
  if (!list_) {
    throw InputError("cannot write '" + (dir / "frames.txt").string() + "'");
  }
}

void TofFolderWriter::add(const Frame& frame) {
  const std::string label = "frame " + std::to_string(count_);
  if (frame.intensity.type() != CV_8UC1 && frame.intensity.type() != CV_16UC1) {
    throw InputError("TofFolderWriter: " + label + " intensity has type " +
                     image_type_name(frame.intensity) + ", expected 8UC1 or 16UC1");
  }
  if (frame.range.type() != CV_32FC1) {
    throw InputError("TofFolderWriter: " + label + " range has type " +
                     image_type_name(frame.range) + ", expected 32FC1 metres");
  }
  if (!frame.confidence.empty() && frame.confidence.type() != CV_32FC1) {
    throw InputError("TofFolderWriter: " + label + " confidence has type " +
                     image_type_name(frame.confidence) + ", expected 32FC1");
  }
  check_image(frame.intensity, intrinsics_, label + " intensity");
  check_image(frame.range, intrinsics_, label + " range");
  if (!frame.confidence.empty()) {
    check_image(frame.confidence, intrinsics_, label + " confidence");
  }

  char name[32];
  std::snprintf(name, sizeof(name), "%06zu.png", count_);
  const std::string intensity_path = std::string("intensity/") + name;
  const std::string range_path = std::string("range/") + name;
  std::string confidence_path = "-";
  write_png(dir_ / intensity_path, frame.intensity);
  write_png(dir_ / range_path, to_raw16(frame.range, options_.range_scale, label + " range"));
  if (!frame.confidence.empty()) {
    confidence_path = std::string("confidence/") + name;
    write_png(dir_ / confidence_path,
              to_raw16(frame.confidence, options_.confidence_scale, label + " confidence"));
  }
  list_ << format_double(frame.timestamp) << ' ' << intensity_path << ' ' << range_path << ' '
        << confidence_path << '\n';
  list_.flush();
  if (!list_) {
    throw InputError("cannot write '" + (dir_ / "frames.txt").string() + "'");
  }
  ++count_;
}

void TofFolderWriter::write_ground_truth(const Trajectory& ground_truth) const {
  write_tum_trajectory(dir_ / "groundtruth.txt", ground_truth);
}

void write_tof_folder(const fs::path& dir, const camera::CameraIntrinsics& intrinsics,
                      camera::RangeType range_type, const std::vector<Frame>& frames,
                      const std::optional<Trajectory>& ground_truth,
                      const TofFolderOptions& options) {
  TofFolderWriter writer(dir, intrinsics, range_type, options);
  for (const Frame& frame : frames) {
    writer.add(frame);
  }
  if (ground_truth) {
    writer.write_ground_truth(*ground_truth);
  }
}

}  // namespace ekfslam::io
