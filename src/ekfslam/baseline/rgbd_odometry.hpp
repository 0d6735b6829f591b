#pragma once
// Frame-to-frame odometry of OpenCV's rgbd module (opencv_contrib 4.6), the baselines of
// `ekfslam run --method cv-*`:
//   cv-rgbd      cv::rgbd::RgbdOdometry     photometric (Steinbrücker et al. 2011)
//   cv-icp       cv::rgbd::ICPOdometry      point-to-plane ICP on depth
//   cv-rgbd-icp  cv::rgbd::RgbdICPOdometry  both terms
//   cv-fast-icp  cv::rgbd::FastICPOdometry  the KinectFusion ICP (bilateral-filtered depth)
// Each step measures the pose of camera k in camera k−1's frame; when OpenCV's compute()
// returns false (too few correspondences, or a motion beyond the limits below) the step is a
// failure: zero motion, flagged. The frame becomes the reference either way.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ekfslam/baseline/baseline_config.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/frontend/feature_extractor.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::baseline {

enum class RgbdOdometryKind { rgbd, icp, rgbd_icp, fast_icp };

/// "cv-rgbd", "cv-icp", "cv-rgbd-icp", "cv-fast-icp".
std::string method_name(RgbdOdometryKind kind);
/// Every baseline's method name, in the order above.
std::vector<std::string> baseline_method_names();
/// The kind of a method name; std::nullopt when it is not a baseline.
std::optional<RgbdOdometryKind> parse_baseline_method(const std::string& method);

/// Throws ConfigError naming the field when a value is out of range.
void validate(const BaselineConfig& config);

/// What the baselines read from a frame besides BaselineConfig: our features config's
/// intensity stretch and confidence threshold, so they see the pixels our VRO sees.
struct BaselineInput {
  frontend::IntensityMapping intensity;
  double min_confidence_ratio = 0.5;
};

enum class RgbdOdometryStatus { first_frame, ok, failed };

/// "first_frame", "ok", "baseline_failed".
const char* to_string(RgbdOdometryStatus status);

struct RgbdOdometryStep {
  RgbdOdometryStatus status = RgbdOdometryStatus::first_frame;
  core::Pose T_prev_cur;         ///< identity unless ok
  std::size_t depth_pixels = 0;  ///< pixels with a usable depth after conversion
  double convert_ms = 0.0;       ///< building the grey and depth images
  double odometry_ms = 0.0;      ///< OpenCV: pyramids, normals and the alignment
};

class RgbdFrameOdometry {
 public:
  /// Throws ConfigError on an invalid configuration.
  RgbdFrameOdometry(RgbdOdometryKind kind, const BaselineConfig& config,
                    const BaselineInput& input);
  ~RgbdFrameOdometry();
  RgbdFrameOdometry(RgbdFrameOdometry&&) noexcept;
  RgbdFrameOdometry& operator=(RgbdFrameOdometry&&) noexcept;

  /// The motion from the previous frame to this one. Every frame must come from the same
  /// camera as the first; throws InputError for a malformed frame.
  RgbdOdometryStep process(const io::Frame& frame);

  RgbdOdometryKind kind() const { return kind_; }

 private:
  struct State;
  RgbdOdometryKind kind_;
  BaselineConfig config_;
  BaselineInput input_;
  std::unique_ptr<State> state_;  ///< created with the first frame's camera
};

}  // namespace ekfslam::baseline
