#include "fuzz/parser_inputs.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ekfslam/config/config.hpp"
#include "ekfslam/io/camera_yaml.hpp"
#include "ekfslam/io/pose_covariance_file.hpp"
#include "ekfslam/io/sr4000_dat.hpp"
#include "ekfslam/io/tof_frame_list.hpp"
#include "ekfslam/io/trajectory.hpp"
#include "ekfslam/io/tum_lists.hpp"

namespace ekfslam::fuzz {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::logic_error("postcondition broken: " + what);
  }
}

void parse_tum_trajectory(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  for (const io::StampedPose& pose : io::parse_tum_trajectory(in, "fuzz.txt")) {
    require(std::isfinite(pose.timestamp), "finite timestamp");
    require(pose.T_world_cam.t.allFinite(), "finite position");
    require(std::abs(pose.T_world_cam.q.norm() - 1.0) < 1e-9, "unit quaternion");
  }
}

void parse_pose_covariances(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  for (const io::StampedCovariance& entry : io::parse_pose_covariances(in, "pose_covariance.txt")) {
    require(std::isfinite(entry.timestamp), "finite timestamp");
    require(entry.covariance.allFinite(), "finite covariance");
    require(entry.covariance == entry.covariance.transpose(), "symmetric covariance");
    require((entry.covariance.diagonal().array() >= 0.0).all(), "non-negative variances");
  }
}

void check_entry(const io::ListEntry& entry) {
  require(std::isfinite(entry.timestamp), "finite timestamp");
  require(!entry.path.empty(), "non-empty path");
  require(!entry.listed_in.empty(), "listed_in names the line");
}

void parse_tum_list(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  const std::vector<io::ListEntry> list = io::parse_tum_list(in, "rgb.txt");
  for (const io::ListEntry& entry : list) {
    check_entry(entry);
  }
  // The list against itself: one to one, within the window, sorted.
  constexpr double kMaxDifference = 0.02;
  const std::vector<io::ImagePair> pairs = io::associate_by_timestamp(list, list, kMaxDifference);
  require(pairs.size() <= list.size(), "at most one pair per entry");
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    require(std::abs(pairs[i].colour.timestamp - pairs[i].depth.timestamp) <= kMaxDifference,
            "pairs within the window");
    require(i == 0 || pairs[i - 1].colour.timestamp <= pairs[i].colour.timestamp,
            "pairs sorted by colour timestamp");
  }
}

void parse_tum_associations(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  for (const io::ImagePair& pair : io::parse_associations(in, "associations.txt", {}, {})) {
    check_entry(pair.colour);
    check_entry(pair.depth);
  }
}

void parse_tof_frame_list(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  const io::TofFrameList list = io::parse_tof_frame_list(in, "frames.txt");
  for (const auto& scale : {list.range_scale, list.confidence_scale}) {
    require(!scale || (std::isfinite(*scale) && *scale > 0.0), "positive scale");
  }
  for (const io::TofFrameEntry& entry : list.frames) {
    require(std::isfinite(entry.timestamp), "finite timestamp");
    require(!entry.intensity.empty() && !entry.range.empty(), "image paths");
  }
}

void parse_sr4000_dat(std::string_view bytes) {
  const io::Sr4000Frame frame =
      io::parse_sr4000_dat(bytes, "fuzz.dat", kFuzzSr4000Width, kFuzzSr4000Height);
  for (const cv::Mat* image : {&frame.z, &frame.x, &frame.y, &frame.amplitude, &frame.confidence}) {
    require(image->type() == CV_32FC1 && image->cols == kFuzzSr4000Width &&
                image->rows == kFuzzSr4000Height,
            "every image of the frame's size");
  }
  require(!frame.timestamp_ms || std::isfinite(*frame.timestamp_ms), "finite time stamp");
  const std::optional<double> tail_timestamp = io::parse_sr4000_timestamp_ms(bytes);
  require(!tail_timestamp || std::isfinite(*tail_timestamp), "finite time stamp from the tail");
}

void parse_camera_yaml(std::string_view bytes) {
  const io::CameraYaml yaml = io::parse_camera_yaml(std::string(bytes), "camera.yaml");
  require(!yaml.width || *yaml.width > 0, "positive width");
  require(!yaml.height || *yaml.height > 0, "positive height");
  if (yaml.has_intrinsics()) {
    const camera::CameraIntrinsics k = io::intrinsics_from_yaml(yaml, 176, 144);
    require(k.width > 0 && k.height > 0 && k.fx > 0.0 && k.fy > 0.0, "valid intrinsics");
  }
}

void parse_config_yaml(std::string_view bytes) {
  const config::Config parsed = config::parse_config(std::string(bytes), "config.yaml");
  // What --dump prints must read back to the same configuration.
  const std::string dumped = config::dump_config(parsed);
  require(config::dump_config(config::parse_config(dumped, "dumped.yaml")) == dumped,
          "dump_config output reads back to the same configuration");
}

}  // namespace

const std::vector<ParserTarget>& parser_targets() {
  static const std::vector<ParserTarget> targets = {
      {"tum_trajectory", parse_tum_trajectory},
      {"pose_covariance", parse_pose_covariances},
      {"tum_list", parse_tum_list},
      {"tum_associations", parse_tum_associations},
      {"tof_frame_list", parse_tof_frame_list},
      {"sr4000_dat", parse_sr4000_dat},
      {"camera_yaml", parse_camera_yaml},
      {"config_yaml", parse_config_yaml},
  };
  return targets;
}

const ParserTarget& parser_target(std::string_view name) {
  for (const ParserTarget& target : parser_targets()) {
    if (name == target.name) {
      return target;
    }
  }
  throw std::invalid_argument("no parser target '" + std::string(name) + "'");
}

}  // namespace ekfslam::fuzz
