#include "ekfslam/io/tum_subsequence.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/output_folder.hpp"
#include "ekfslam/io/text_fields.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/io/tum_dataset.hpp"

namespace ekfslam::io {

namespace fs = std::filesystem;

namespace {

void check(const TumSubsequenceOptions& o) {
  require_config(o.step >= 1, "subsequence step", ">= 1", static_cast<double>(o.step));
  require_config(!o.max_frames || *o.max_frames >= 1, "subsequence max frames", ">= 1",
                 static_cast<double>(o.max_frames.value_or(0)));
  require_config(std::isfinite(o.contrast) && o.contrast > 0.0 && o.contrast <= 1.0,
                 "subsequence contrast", "in (0, 1]", o.contrast);
  require_config(std::isfinite(o.blur_sigma_px) && o.blur_sigma_px >= 0.0, "subsequence blur",
                 ">= 0", o.blur_sigma_px);
}

std::string stamp(double timestamp) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", timestamp);
  return buffer;
}

/// The colour image of `entry` with less contrast and blurred, written as out_dir/rgb/NAME.png;
/// returns its path relative to out_dir.
std::string write_degraded(const fs::path& source, const ListEntry& entry, const fs::path& out_dir,
                           const TumSubsequenceOptions& o) {
  const fs::path in = source / entry.path;
  const cv::Mat image = cv::imread(in.string(), cv::IMREAD_COLOR);
  if (image.empty()) {
    throw InputError("cannot read the colour image '" + in.string() + "' (" + entry.listed_in +
                     ")");
  }
  const cv::Scalar mean = cv::mean(image);
  cv::Mat degraded;
  image.convertTo(degraded, CV_32FC3);
  degraded = degraded * o.contrast + mean * (1.0 - o.contrast);
  degraded.convertTo(degraded, CV_8UC3);  // rounds and saturates
  if (o.blur_sigma_px > 0.0) {
    cv::GaussianBlur(degraded, degraded, cv::Size(0, 0), o.blur_sigma_px);
  }
  const std::string relative = "rgb/" + fs::path(entry.path).stem().string() + ".png";
  if (!cv::imwrite((out_dir / relative).string(), degraded)) {
    throw InputError("cannot write '" + (out_dir / relative).string() + "'");
  }
  return relative;
}

}  // namespace

TumSubsequence write_tum_subsequence(const fs::path& source, const fs::path& out_dir,
                                     const TumSubsequenceOptions& options) {
  check(options);
  const std::vector<ImagePair> pairs = read_tum_pairs(source);
  std::vector<ImagePair> kept;
  for (std::size_t i = 0; i < pairs.size(); i += options.step) {
    if (options.max_frames && kept.size() == *options.max_frames) {
      break;
    }
    kept.push_back(pairs[i]);
  }
  create_output_folder(out_dir, "the derived sequence's folder", "give a folder you can write");
  if (options.degrades_images()) {
    create_output_folder(out_dir / "rgb", "the derived sequence's folder",
                         "give a folder you can write");
  }
  const fs::path root = fs::absolute(source).lexically_normal();
  TumSubsequence out;
  std::string rgb = "# colour images: every " + std::to_string(options.step) + "th frame of " +
                    root.string() + "\n# timestamp filename\n";
  std::string depth = "# depth images: every " + std::to_string(options.step) + "th frame of " +
                      root.string() + "\n# timestamp filename\n";
  std::string associations;
  for (const ImagePair& pair : kept) {
    std::string colour_path = (root / pair.colour.path).lexically_normal().string();
    if (options.degrades_images()) {
      colour_path = write_degraded(root, pair.colour, out_dir, options);
      ++out.images_written;
    }
    const std::string depth_path = (root / pair.depth.path).lexically_normal().string();
    const std::string t_colour = stamp(pair.colour.timestamp),
                      t_depth = stamp(pair.depth.timestamp);
    rgb += t_colour + " " + colour_path + "\n";
    depth += t_depth + " " + depth_path + "\n";
    associations += t_colour + " " + colour_path + " " + t_depth + " " + depth_path + "\n";
  }
  for (const auto& [name, text] : {std::pair<const char*, const std::string&>{"rgb.txt", rgb},
                                   {"depth.txt", depth},
                                   {"associations.txt", associations}}) {
    write_text_file(out_dir / name, "list file", [&](std::ostream& out) { out << text; });
  }
  out.frames = kept.size();

  std::error_code ec;
  if (fs::is_regular_file(root / "groundtruth.txt", ec)) {
    const double first = kept.front().colour.timestamp - kTumMaxTimeDifference;
    const double last = kept.back().colour.timestamp + kTumMaxTimeDifference;
    Trajectory truth;
    for (const StampedPose& pose : read_tum_trajectory(root / "groundtruth.txt")) {
      if (pose.timestamp >= first && pose.timestamp <= last) {
        truth.push_back(pose);
      }
    }
    write_tum_trajectory(out_dir / "groundtruth.txt", truth);
  }
  if (fs::is_regular_file(root / "camera.yaml", ec)) {
    fs::copy_file(root / "camera.yaml", out_dir / "camera.yaml",
                  fs::copy_options::overwrite_existing, ec);
    if (ec) {
      throw InputError("cannot copy '" + (root / "camera.yaml").string() + "' into '" +
                       out_dir.string() + "': " + ec.message());
    }
  }
  return out;
}

}  // namespace ekfslam::io
