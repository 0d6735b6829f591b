#include "ekfslam/baseline/rgbd_odometry.hpp"

#include <opencv2/rgbd.hpp>

#include <cmath>

#include "ekfslam/baseline/rgbd_input.hpp"
#include "ekfslam/core/error.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/stopwatch.hpp"

namespace ekfslam::baseline {
namespace {

constexpr RgbdOdometryKind kKinds[] = {RgbdOdometryKind::rgbd, RgbdOdometryKind::icp,
                                       RgbdOdometryKind::rgbd_icp, RgbdOdometryKind::fast_icp};

// The limits every cv::rgbd odometry but FastICP shares.
template <class Odometry>
cv::Ptr<cv::rgbd::Odometry> with_limits(cv::Ptr<Odometry> odometry, const BaselineConfig& c) {
  odometry->setMaxDepth(c.max_depth_m);
  odometry->setMaxDepthDiff(c.max_depth_difference_m);
  odometry->setMaxTranslation(c.max_translation_m);
  odometry->setMaxRotation(c.max_rotation_deg);
  return odometry;
}

cv::Ptr<cv::rgbd::Odometry> make_odometry(RgbdOdometryKind kind, const BaselineConfig& config,
                                          const cv::Mat& K) {
  switch (kind) {
    case RgbdOdometryKind::rgbd:
      return with_limits(cv::rgbd::RgbdOdometry::create(K), config);
    case RgbdOdometryKind::icp:
      return with_limits(cv::rgbd::ICPOdometry::create(K), config);
    case RgbdOdometryKind::rgbd_icp:
      return with_limits(cv::rgbd::RgbdICPOdometry::create(K), config);
    case RgbdOdometryKind::fast_icp:
      return cv::rgbd::FastICPOdometry::create(K,
                                               static_cast<float>(config.max_depth_difference_m));
  }
  throw std::logic_error("unknown RgbdOdometryKind");
}

/// The pose of a 4×4 CV_64F rigid transform; std::nullopt when it is not finite.
std::optional<core::Pose> pose_from_matrix(const cv::Mat& Rt) {
  if (Rt.rows != 4 || Rt.cols != 4 || Rt.type() != CV_64FC1 || !cv::checkRange(Rt)) {
    return std::nullopt;
  }
  Mat3 R;
  core::Pose T;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      R(r, c) = Rt.at<double>(r, c);
    }
    T.t[r] = Rt.at<double>(r, 3);
  }
  T.q = core::quat_from_rotation_matrix(R);
  return T;
}

}  // namespace

std::string method_name(RgbdOdometryKind kind) {
  switch (kind) {
    case RgbdOdometryKind::rgbd:
      return "cv-rgbd";
    case RgbdOdometryKind::icp:
      return "cv-icp";
    case RgbdOdometryKind::rgbd_icp:
      return "cv-rgbd-icp";
    case RgbdOdometryKind::fast_icp:
      return "cv-fast-icp";
  }
  return "unknown";
}

std::vector<std::string> baseline_method_names() {
  std::vector<std::string> names;
  for (const RgbdOdometryKind kind : kKinds) {
    names.push_back(method_name(kind));
  }
  return names;
}

std::optional<RgbdOdometryKind> parse_baseline_method(const std::string& method) {
  for (const RgbdOdometryKind kind : kKinds) {
    if (method == method_name(kind)) {
      return kind;
    }
  }
  return std::nullopt;
}

void validate(const BaselineConfig& c) {
  require_config(std::isfinite(c.max_depth_m) && c.max_depth_m > 0.0, "BaselineConfig.max_depth_m",
                 "finite and > 0", c.max_depth_m);
  require_config(std::isfinite(c.max_depth_difference_m) && c.max_depth_difference_m > 0.0,
                 "BaselineConfig.max_depth_difference_m", "finite and > 0",
                 c.max_depth_difference_m);
  require_config(std::isfinite(c.max_translation_m) && c.max_translation_m > 0.0,
                 "BaselineConfig.max_translation_m", "finite and > 0", c.max_translation_m);
  require_config(
      std::isfinite(c.max_rotation_deg) && c.max_rotation_deg > 0.0 && c.max_rotation_deg <= 180.0,
      "BaselineConfig.max_rotation_deg", "in (0, 180]", c.max_rotation_deg);
}

const char* to_string(RgbdOdometryStatus status) {
  switch (status) {
    case RgbdOdometryStatus::first_frame:
      return "first_frame";
    case RgbdOdometryStatus::ok:
      return "ok";
    case RgbdOdometryStatus::failed:
      return "baseline_failed";
  }
  return "unknown";
}

struct RgbdFrameOdometry::State {
  RgbdInputConverter converter;
  cv::Ptr<cv::rgbd::Odometry> odometry;
  cv::Ptr<cv::rgbd::OdometryFrame> previous;  ///< with the pyramids OpenCV cached on it
};

RgbdFrameOdometry::RgbdFrameOdometry(RgbdOdometryKind kind, const BaselineConfig& config,
                                     const BaselineInput& input)
    : kind_(kind), config_(config), input_(input) {
  validate(config_);
  require_config(input.min_confidence_ratio >= 0.0 && input.min_confidence_ratio <= 1.0,
                 "BaselineInput.min_confidence_ratio", "in [0, 1]", input.min_confidence_ratio);
}

RgbdFrameOdometry::~RgbdFrameOdometry() = default;
RgbdFrameOdometry::RgbdFrameOdometry(RgbdFrameOdometry&&) noexcept = default;
RgbdFrameOdometry& RgbdFrameOdometry::operator=(RgbdFrameOdometry&&) noexcept = default;

RgbdOdometryStep RgbdFrameOdometry::process(const io::Frame& frame) {
  RgbdOdometryStep step;
  const core::TimePoint convert_start = core::now();
  if (!state_) {
    RgbdInputConverter converter(frame.camera, input_.intensity, input_.min_confidence_ratio);
    cv::Ptr<cv::rgbd::Odometry> odometry = make_odometry(kind_, config_, converter.camera_matrix());
    state_ = std::make_unique<State>(State{std::move(converter), std::move(odometry), {}});
  }
  RgbdImages images = state_->converter.convert(frame);
  step.depth_pixels = static_cast<std::size_t>(cv::countNonZero(images.depth));
  auto current = cv::makePtr<cv::rgbd::OdometryFrame>(images.grey, images.depth);
  step.convert_ms = core::ms_since(convert_start);

  if (state_->previous) {
    const core::TimePoint odometry_start = core::now();
    // dst_p = Rt · src_p with src = this frame, dst = the previous one: Rt = T_prev_cur.
    cv::Mat Rt;
    const bool ok = state_->odometry->compute(current, state_->previous, Rt);
    const std::optional<core::Pose> T_prev_cur = ok ? pose_from_matrix(Rt) : std::nullopt;
    step.odometry_ms = core::ms_since(odometry_start);
    step.status = T_prev_cur ? RgbdOdometryStatus::ok : RgbdOdometryStatus::failed;
    if (T_prev_cur) {
      step.T_prev_cur = *T_prev_cur;
    }
  }
  state_->previous = current;
  return step;
}

}  // namespace ekfslam::baseline
