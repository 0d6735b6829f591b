#include "ekfslam/io/sr4000_dataset.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/camera_fit.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "ekfslam/io/dataset_base.hpp"
#include "ekfslam/io/sr4000_dat.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

/// The images of a frame: camera-frame points (−x, −y, z), range, intensity (amplitude)
/// and confidence, with invalid pixels zeroed.
struct SensorImages {
  cv::Mat points, range, intensity, confidence;
};

SensorImages convert(const Sr4000Frame& dat, camera::RangeType range_type) {
  const int rows = dat.z.rows, cols = dat.z.cols;
  SensorImages frame;
  frame.points.create(rows, cols, CV_32FC3);
  frame.range.create(rows, cols, CV_32FC1);
  frame.intensity.create(rows, cols, CV_16UC1);
  frame.confidence.create(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r) {
    const float* z = dat.z.ptr<float>(r);
    const float* x = dat.x.ptr<float>(r);
    const float* y = dat.y.ptr<float>(r);
    const float* amplitude = dat.amplitude.ptr<float>(r);
    const float* confidence = dat.confidence.ptr<float>(r);
    auto* points = frame.points.ptr<cv::Vec3f>(r);
    auto* range = frame.range.ptr<float>(r);
    auto* intensity = frame.intensity.ptr<std::uint16_t>(r);
    auto* conf = frame.confidence.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const float a = std::isfinite(amplitude[c]) ? amplitude[c] : 0.0f;
      intensity[c] = static_cast<std::uint16_t>(std::clamp(std::round(a), 0.0f, 65535.0f));
      if (sr4000_pixel_valid(x[c], y[c], z[c], a)) {
        const cv::Vec3f p(-x[c], -y[c], z[c]);
        points[c] = p;
        range[c] = range_type == camera::RangeType::radial ? static_cast<float>(cv::norm(p)) : z[c];
        conf[c] = std::isfinite(confidence[c]) ? confidence[c] : 0.0f;
      } else {
        points[c] = cv::Vec3f(0.0f, 0.0f, 0.0f);
        range[c] = 0.0f;
        conf[c] = 0.0f;
      }
    }
  }
  return frame;
}

class Sr4000Dataset final : public DatasetBase {
 public:
  Sr4000Dataset(DatasetInfo info, std::vector<fs::path> files)
      : DatasetBase(std::move(info)), files_(std::move(files)) {}

  Frame frame(std::size_t index) const override {
    Frame frame = empty_frame(index);
    const Sr4000Frame dat = read_sr4000_dat(files_[index], camera().width(), camera().height());
    SensorImages images = convert(dat, range_type());
    frame.points = std::move(images.points);
    frame.range = std::move(images.range);
    frame.intensity = std::move(images.intensity);
    frame.confidence = std::move(images.confidence);
    return frame;
  }

 private:
  std::vector<fs::path> files_;
};

/// Time stamps of every file (ms → s) when all are present and strictly increasing;
/// otherwise index × kSr4000FallbackFramePeriod, with `note` saying why.
std::vector<double> read_timestamps(const std::vector<fs::path>& files, std::string& note) {
  std::vector<double> timestamps;
  for (const fs::path& file : files) {
    const auto ms = read_sr4000_timestamp_ms(file);
    if (!ms) {
      note = "no time stamp in " + file.filename().string();
      break;
    }
    if (!timestamps.empty() && !(*ms / 1000.0 > timestamps.back())) {
      note = "time stamps not increasing at " + file.filename().string();
      break;
    }
    timestamps.push_back(*ms / 1000.0);
  }
  if (timestamps.size() != files.size()) {
    timestamps.clear();
    for (std::size_t i = 0; i < files.size(); ++i) {
      timestamps.push_back(static_cast<double>(i) * kSr4000FallbackFramePeriod);
    }
  }
  return timestamps;
}

}  // namespace

std::vector<fs::path> list_sr4000_files(const fs::path& root) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    std::string extension = it->path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".dat" && it->is_regular_file(ec)) {
      files.push_back(it->path());
    }
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  return files;
}

std::unique_ptr<Dataset> open_sr4000_dataset(const fs::path& root, const DatasetOptions&) {
  std::vector<fs::path> files = list_sr4000_files(root);
  if (files.empty()) {
    throw InputError("'" + root.string() +
                     "' holds no .dat files: an sr4000 dataset is a "
                     "folder of MESA SwissRanger ASCII .dat frames");
  }
  const std::optional<CameraYaml> yaml = read_camera_yaml_if_present(root / "camera.yaml");
  const camera::RangeType range_type =
      yaml ? yaml->range_type.value_or(camera::RangeType::z_depth) : camera::RangeType::z_depth;

  std::optional<camera::CameraIntrinsics> intrinsics;
  std::string source;
  if (yaml && yaml->has_intrinsics()) {
    intrinsics = intrinsics_from_yaml(*yaml, kSr4000Width, kSr4000Height);
    source = "camera.yaml (" + yaml->path.string() + ")";
  } else {
    const int width = yaml ? yaml->width.value_or(kSr4000Width) : kSr4000Width;
    const int height = yaml ? yaml->height.value_or(kSr4000Height) : kSr4000Height;
    const Sr4000Frame first = read_sr4000_dat(files.front(), width, height);
    const cv::Mat points = convert(first, camera::RangeType::z_depth).points;
    const std::string name = files.front().filename().string();
    const CameraFit fit = fit_camera_to_points(points, files.front().string());
    intrinsics = fit.intrinsics;
    char rms[128];
    std::snprintf(rms, sizeof(rms), "rms %.2f px over %zu pixels (pinhole only: rms %.2f px)",
                  camera_rms_residual(camera::PinholeCamera(fit.intrinsics), points),
                  fit.pixel_count, fit.pinhole_rms_px);
    source = "fitted to sensor points of " + name + ": " + describe_intrinsics(fit.intrinsics) +
             ", " + rms;
  }

  std::string timestamp_note;
  std::vector<double> timestamps = read_timestamps(files, timestamp_note);
  if (!timestamp_note.empty()) {
    source += "; timestamps: frame index / " +
              std::to_string(static_cast<int>(std::lround(1.0 / kSr4000FallbackFramePeriod))) +
              " s (" + timestamp_note + ")";
  }
  DatasetInfo info{DatasetFormat::sr4000,
                   root,
                   camera::PinholeCamera(*intrinsics),
                   range_type,
                   std::nullopt,
                   {},
                   source,
                   std::move(timestamps)};
  read_ground_truth_if_present(root, info);
  return std::make_unique<Sr4000Dataset>(std::move(info), std::move(files));
}

}  // namespace ekfslam::io
