#include "ekfslam/frontend/feature_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/frontend/depth_edge.hpp"
#include "ekfslam/frontend/range_sampling.hpp"
#include "ekfslam/frontend/usable_pixels.hpp"

namespace ekfslam::frontend {

namespace {

constexpr int kOrbDefaultFeatures = 500;
constexpr std::size_t kSiftDimension = 128;  // floats
constexpr std::size_t kOrbDimension = 32;    // bytes

std::string type_name(const cv::Mat& m) {
  return cv::typeToString(m.type());
}

void validate(const IntensityMapping& m) {
  require_config(
      std::isfinite(m.low_percentile) && m.low_percentile >= 0.0 && m.low_percentile < 100.0,
      "IntensityMapping.low_percentile", "in [0, 100)", m.low_percentile);
  require_config(std::isfinite(m.high_percentile) && m.high_percentile > m.low_percentile &&
                     m.high_percentile <= 100.0,
                 "IntensityMapping.high_percentile", "in (low_percentile, 100]", m.high_percentile);
  require_config(std::isfinite(m.gamma) && m.gamma > 0.0, "IntensityMapping.gamma",
                 "finite and > 0", m.gamma);
}

void validate(const FeatureConfig& c) {
  require_config(c.max_features >= 0, "FeatureConfig.max_features", ">= 0 (0 = detector default)",
                 c.max_features);
  require_config(
      std::isfinite(c.max_keypoints_per_kilopixel) && c.max_keypoints_per_kilopixel >= 0.0,
      "FeatureConfig.max_keypoints_per_kilopixel", "finite and >= 0 (0 = no budget)",
      c.max_keypoints_per_kilopixel);
  require_config(std::isfinite(c.min_confidence_ratio) && c.min_confidence_ratio >= 0.0 &&
                     c.min_confidence_ratio <= 1.0,
                 "FeatureConfig.min_confidence_ratio", "in [0, 1]", c.min_confidence_ratio);
  require_config(std::isfinite(c.sift_contrast_threshold) && c.sift_contrast_threshold >= 0.0,
                 "FeatureConfig.sift_contrast_threshold", "finite and >= 0",
                 c.sift_contrast_threshold);
  require_config(std::isfinite(c.sift_edge_threshold) && c.sift_edge_threshold > 0.0,
                 "FeatureConfig.sift_edge_threshold", "finite and > 0", c.sift_edge_threshold);
  require_config(c.sift_octave_layers >= 1, "FeatureConfig.sift_octave_layers", ">= 1",
                 c.sift_octave_layers);
  require_config(c.depth_edge_radius_px >= 0, "FeatureConfig.depth_edge_radius_px",
                 ">= 0 (0 = off)", c.depth_edge_radius_px);
  require_config(std::isfinite(c.depth_edge_sigmas) && c.depth_edge_sigmas > 0.0,
                 "FeatureConfig.depth_edge_sigmas", "finite and > 0", c.depth_edge_sigmas);
  require_config(c.detection_max_width >= 0, "FeatureConfig.detection_max_width",
                 ">= 0 (0 = never)", c.detection_max_width);
  require_config(c.min_keypoints >= 0, "FeatureConfig.min_keypoints", ">= 0 (0 = one pass)",
                 c.min_keypoints);
  require_config(std::isfinite(c.adaptive_contrast_divisor) && c.adaptive_contrast_divisor >= 1.0,
                 "FeatureConfig.adaptive_contrast_divisor", "finite and >= 1",
                 c.adaptive_contrast_divisor);
  validate(c.intensity);
}

/// The value at rank round(p/100 · (n − 1)) of the sorted values, from a histogram.
int percentile_from_histogram(const std::vector<std::uint32_t>& histogram, std::size_t n,
                              int first_bin, double percentile) {
  const auto rank =
      static_cast<std::size_t>(std::llround(percentile / 100.0 * static_cast<double>(n - 1)));
  std::size_t cumulative = 0;
  for (int v = first_bin; v < static_cast<int>(histogram.size()); ++v) {
    cumulative += histogram[static_cast<std::size_t>(v)];
    if (cumulative > rank) {
      return v;
    }
  }
  return static_cast<int>(histogram.size()) - 1;
}

cv::Mat stretch_16u(const cv::Mat& intensity, const IntensityMapping& mapping) {
  constexpr int kLevels = 1 << 16;
  std::vector<std::uint32_t> histogram(kLevels, 0);
  for (int r = 0; r < intensity.rows; ++r) {
    const auto* row = intensity.ptr<std::uint16_t>(r);
    for (int c = 0; c < intensity.cols; ++c) {
      ++histogram[row[c]];
    }
  }
  const std::size_t total = intensity.total();
  const std::size_t zeros = histogram[0];
  // Percentiles over the valid (non-zero) pixels, or over all of them when none is valid.
  const bool any_valid = zeros < total;
  const std::size_t n = any_valid ? total - zeros : total;
  const int first_bin = any_valid ? 1 : 0;
  const int lo = percentile_from_histogram(histogram, n, first_bin, mapping.low_percentile);
  const int hi = percentile_from_histogram(histogram, n, first_bin, mapping.high_percentile);

  cv::Mat out(intensity.size(), CV_8UC1);
  if (hi <= lo) {  // blank or saturated: nothing to stretch
    out.setTo(cv::Scalar(0));
    return out;
  }
  // Look-up table: 0 below lo, 255 from hi on, the stretched (and gamma-mapped) ramp between.
  std::vector<std::uint8_t> lut(kLevels, 255);
  std::fill(lut.begin(), lut.begin() + lo + 1, std::uint8_t{0});
  const double span = static_cast<double>(hi - lo);
  const double exponent = 1.0 / mapping.gamma;
  for (int v = lo + 1; v < hi; ++v) {
    double t = static_cast<double>(v - lo) / span;
    if (exponent != 1.0) {
      t = std::pow(t, exponent);
    }
    lut[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(std::lround(255.0 * t));
  }
  for (int r = 0; r < intensity.rows; ++r) {
    const auto* in = intensity.ptr<std::uint16_t>(r);
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < intensity.cols; ++c) {
      o[c] = lut[in[c]];
    }
  }
  return out;
}

}  // namespace

cv::Mat to_detector_image(const cv::Mat& intensity, const IntensityMapping& mapping) {
  validate(mapping);
  if (intensity.type() == CV_8UC1) {
    return intensity;  // shares the buffer
  }
  if (intensity.type() != CV_16UC1) {
    throw InputError("to_detector_image: intensity must be CV_8UC1 or CV_16UC1, not " +
                     type_name(intensity));
  }
  if (intensity.empty()) {
    return cv::Mat(intensity.size(), CV_8UC1);
  }
  return stretch_16u(intensity, mapping);
}

DetectorImage detector_image(const io::Frame& frame, const IntensityMapping& mapping,
                             FalloffVote* vote) {
  DetectorImage out;
  if (mapping.range_compensation != RangeCompensation::none && frame.intensity.type() == CV_16UC1 &&
      !frame.range.empty()) {
    validate(mapping);
    if (mapping.range_compensation == RangeCompensation::automatic) {
      out.falloff_exponent =
          amplitude_falloff_exponent(frame.intensity, frame.range, frame.range_type, frame.camera);
    }
    out.range_compensated =
        mapping.range_compensation == RangeCompensation::squared ||
        (vote ? vote->compensate(out.falloff_exponent)
              : out.falloff_exponent < kRawFalloffBelow);  // NaN: not compensated
  }
  out.image = out.range_compensated
                  ? stretch_16u(range_compensated_amplitude(frame.intensity, frame.range,
                                                            frame.range_type, frame.camera),
                                mapping)
                  : to_detector_image(frame.intensity, mapping);
  return out;
}

cv::Mat to_detector_image(const io::Frame& frame, const IntensityMapping& mapping) {
  return detector_image(frame, mapping).image;
}

namespace {

/// A non-negative count held in a double, as an int (saturating at the largest int).
int count_to_int(double count) {
  return count >= static_cast<double>(std::numeric_limits<int>::max())
             ? std::numeric_limits<int>::max()
             : static_cast<int>(count);
}

/// OpenCV's SIFT keeps its strongest nfeatures of the whole image and only then drops those
/// outside the mask: ask for the budget divided by the mask's usable fraction, so that about
/// `budget` usable keypoints are described.
int sift_retained_keypoints(int budget, const cv::Mat& mask) {
  if (budget <= 0 || mask.empty()) {
    return budget;
  }
  const double usable =
      static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(mask.total());
  return count_to_int(std::ceil(static_cast<double>(budget) / std::max(usable, 1e-6)));
}

}  // namespace

int sift_keypoint_budget(const FeatureConfig& config, double pixels) {
  if (config.max_keypoints_per_kilopixel <= 0.0) {
    return config.max_features;
  }
  const int density =
      count_to_int(std::max(1.0, std::floor(config.max_keypoints_per_kilopixel * pixels / 1000.0)));
  return config.max_features > 0 ? std::min(config.max_features, density) : density;
}

struct FeatureExtractor::Detector {
  cv::Ptr<cv::Feature2D> orb;
  DescriptorKind kind = DescriptorKind::float_l2;
  std::size_t dimension = 0;
  int descriptor_type = CV_32F;
};

FeatureExtractor::FeatureExtractor(const FeatureConfig& config)
    : config_(config), detector_(std::make_unique<Detector>()) {
  validate(config_);
  if (config_.type == FeatureType::sift) {
    detector_->kind = DescriptorKind::float_l2;
    detector_->dimension = kSiftDimension;
    detector_->descriptor_type = CV_32F;
  } else {
    detector_->orb =
        cv::ORB::create(config_.max_features > 0 ? config_.max_features : kOrbDefaultFeatures);
    detector_->kind = DescriptorKind::binary_hamming;
    detector_->dimension = kOrbDimension;
    detector_->descriptor_type = CV_8U;
  }
}

FeatureExtractor::~FeatureExtractor() = default;
FeatureExtractor::FeatureExtractor(FeatureExtractor&&) noexcept = default;
FeatureExtractor& FeatureExtractor::operator=(FeatureExtractor&&) noexcept = default;

FrameFeatures FeatureExtractor::extract(const io::Frame& frame) {
  validate_frame(frame, "FeatureExtractor");
  const DetectorImage detected = detector_image(frame, config_.intensity, &falloff_vote_);
  const cv::Mat& image = detected.image;
  const float threshold = confidence_threshold(frame, config_.min_confidence_ratio);
  cv::Mat mask;
  if (config_.mask_unusable_pixels) {
    mask = usable_pixel_mask(frame, threshold);
  }
  const int max_width = config_.detection_max_width;
  const double scale =
      max_width > 0 && image.cols > max_width ? static_cast<double>(max_width) / image.cols : 1.0;
  FrameFeatures out = extract_pass(frame, image, mask, threshold, scale, false);
  out.detection_passes = 1;

  // Adaptive detection (FeatureConfig::min_keypoints): more sensitive passes while too few
  // keypoints are usable; the pass with the most is kept.
  const auto wanted = static_cast<std::size_t>(config_.min_keypoints);
  const auto try_pass = [&](double pass_scale, bool sensitive) {
    if (out.keypoints.size() >= wanted) {
      return;
    }
    FrameFeatures more = extract_pass(frame, image, mask, threshold, pass_scale, sensitive);
    more.detection_passes = out.detection_passes + 1;
    if (more.keypoints.size() > out.keypoints.size()) {
      out = std::move(more);
    } else {
      out.detection_passes = more.detection_passes;
    }
  };
  if (scale < 1.0) {
    try_pass(1.0, false);
  }
  if (config_.type == FeatureType::sift) {
    try_pass(1.0, true);  // the contrast threshold / adaptive_contrast_divisor
  }
  out.camera = frame.camera;
  out.range_compensated = detected.range_compensated;
  out.amplitude_falloff = detected.falloff_exponent;
  return out;
}

FrameFeatures FeatureExtractor::extract_pass(const io::Frame& frame, const cv::Mat& image,
                                             const cv::Mat& mask, float threshold, double scale,
                                             bool sensitive) const {
  FrameFeatures out;
  cv::Ptr<cv::Feature2D> detector = detector_->orb;
  if (config_.type == FeatureType::sift) {
    const double detected_pixels = static_cast<double>(image.total()) * scale * scale;
    detector = cv::SIFT::create(
        sift_retained_keypoints(sift_keypoint_budget(config_, detected_pixels), mask),
        config_.sift_octave_layers,
        sensitive ? config_.sift_contrast_threshold / config_.adaptive_contrast_divisor
                  : config_.sift_contrast_threshold,
        config_.sift_edge_threshold);
  }
  out.descriptors = Descriptors(detector_->kind, detector_->dimension);
  const bool has_confidence = !frame.confidence.empty();
  std::vector<cv::KeyPoint> cv_keypoints;
  cv::Mat cv_descriptors;
  if (scale < 1.0) {
    cv::Mat small, small_mask;
    cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
    if (!mask.empty()) {
      cv::resize(mask, small_mask, small.size(), 0.0, 0.0, cv::INTER_NEAREST);
    }
    detector->detectAndCompute(small, small_mask, cv_keypoints, cv_descriptors);
    for (cv::KeyPoint& kp : cv_keypoints) {  // pixel centres: (x + 0.5) / scale − 0.5
      kp.pt.x = static_cast<float>((kp.pt.x + 0.5) / scale - 0.5);
      kp.pt.y = static_cast<float>((kp.pt.y + 0.5) / scale - 0.5);
      kp.size = static_cast<float>(kp.size / scale);
    }
  } else {
    detector->detectAndCompute(image, mask, cv_keypoints, cv_descriptors);
  }
  out.detected = cv_keypoints.size();
  if (cv_keypoints.empty() || cv_descriptors.empty()) {
    return out;
  }
  if (cv_descriptors.rows != static_cast<int>(cv_keypoints.size()) ||
      cv_descriptors.cols != static_cast<int>(detector_->dimension) ||
      cv_descriptors.depth() != detector_->descriptor_type) {
    // OpenCV broke its own contract; not an expected outcome.
    throw std::logic_error("FeatureExtractor: detector returned " +
                           std::to_string(cv_descriptors.rows) + " descriptors of " +
                           type_name(cv_descriptors) + " x" + std::to_string(cv_descriptors.cols) +
                           " for " + std::to_string(cv_keypoints.size()) + " keypoints");
  }

  const bool has_points = !frame.points.empty();

  out.keypoints.reserve(cv_keypoints.size());
  out.descriptors.reserve(cv_keypoints.size());
  const int cols = image.cols;
  const int rows = image.rows;
  for (std::size_t i = 0; i < cv_keypoints.size(); ++i) {
    const cv::KeyPoint& kp = cv_keypoints[i];
    const int u = std::clamp(static_cast<int>(std::lround(kp.pt.x)), 0, cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(kp.pt.y)), 0, rows - 1);

    // Range first: a pixel without a valid 3-D point counts as invalid range even when its
    // confidence is low too.
    const float range = frame.range.at<float>(v, u);
    const cv::Vec3f* sensor_point = has_points ? &frame.points.at<cv::Vec3f>(v, u) : nullptr;
    if (!(std::isfinite(range) && range > 0.0f) ||
        (sensor_point && !valid_sensor_point(*sensor_point))) {
      ++out.dropped_invalid_range;
      continue;
    }
    if (has_confidence && !(frame.confidence.at<float>(v, u) >= threshold)) {
      ++out.dropped_low_confidence;  // SPEC §2.2; NaN confidence counts as low
      continue;
    }
    if (config_.depth_edge_radius_px > 0 &&
        on_depth_edge(
            frame.range, u, v, config_.depth_edge_radius_px,
            config_.depth_edge_sigmas * camera::range_sigma_m(range, config_.point_noise))) {
      ++out.dropped_depth_edge;
      continue;
    }

    Keypoint keypoint;
    keypoint.pixel = Vec2(kp.pt.x, kp.pt.y);
    const RangeSample sample =
        sample_range(frame.range, frame.points, keypoint.pixel, u, v,
                     camera::range_sigma_m(range, config_.point_noise), config_.range_sampling);
    const std::optional<camera::CameraPoint> point =
        sample.sensor_point
            ? camera::camera_point_from_sensor(frame.camera, *sample.sensor_point, frame.range_type,
                                               config_.point_noise)
            : camera::camera_point_from_pixel(frame.camera, keypoint.pixel, sample.range,
                                              frame.range_type, config_.point_noise);
    if (!point) {
      ++out.dropped_invalid_range;
      continue;
    }
    keypoint.p_cam = point->p_cam;
    keypoint.p_cam_covariance = point->covariance;
    keypoint.range = sample.range;
    keypoint.response = kp.response;
    keypoint.size = kp.size;
    keypoint.angle = kp.angle;
    keypoint.octave = kp.octave;
    out.keypoints.push_back(keypoint);
    if (detector_->kind == DescriptorKind::float_l2) {
      out.descriptors.push_back_floats(cv_descriptors.ptr<float>(static_cast<int>(i)));
    } else {
      out.descriptors.push_back_bytes(cv_descriptors.ptr<std::uint8_t>(static_cast<int>(i)));
    }
  }
  return out;
}

}  // namespace ekfslam::frontend
