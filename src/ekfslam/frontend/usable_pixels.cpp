#include "ekfslam/frontend/usable_pixels.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "ekfslam/core/error.hpp"

namespace ekfslam::frontend {
namespace {

std::string type_name(const cv::Mat& m) {
  return cv::typeToString(m.type());
}

}  // namespace

void validate_frame(const io::Frame& frame, const char* who) {
  const cv::Mat& intensity = frame.intensity;
  if (intensity.empty()) {
    throw InputError(std::string(who) + ": frame has no intensity image");
  }
  if (intensity.type() != CV_8UC1 && intensity.type() != CV_16UC1) {
    throw InputError(std::string(who) + ": intensity must be CV_8UC1 or CV_16UC1, not " +
                     type_name(intensity));
  }
  auto check = [&](const cv::Mat& m, int type, const char* name, bool optional) {
    if (optional && m.empty()) {
      return;
    }
    if (m.type() != type || m.size() != intensity.size()) {
      throw InputError(std::string(who) + ": " + name + " must be " + cv::typeToString(type) +
                       " of " + std::to_string(intensity.cols) + "x" +
                       std::to_string(intensity.rows) + ", got " + type_name(m) + " of " +
                       std::to_string(m.cols) + "x" + std::to_string(m.rows));
    }
  };
  check(frame.range, CV_32FC1, "range", false);
  check(frame.confidence, CV_32FC1, "confidence", true);
  check(frame.points, CV_32FC3, "points", true);
}

float confidence_threshold(const io::Frame& frame, double min_confidence_ratio) {
  const cv::Mat& confidence = frame.confidence;
  float best = 0.0f;
  for (int r = 0; r < confidence.rows; ++r) {
    const auto* row = confidence.ptr<float>(r);
    for (int c = 0; c < confidence.cols; ++c) {
      if (std::isfinite(row[c]) && row[c] > best) {
        best = row[c];
      }
    }
  }
  return static_cast<float>(min_confidence_ratio) * best;
}

bool valid_sensor_point(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0.0f;
}

cv::Mat usable_pixel_mask(const io::Frame& frame, float confidence_threshold) {
  cv::Mat mask(frame.range.size(), CV_8UC1);
  const bool has_confidence = !frame.confidence.empty();
  const bool has_points = !frame.points.empty();
  for (int r = 0; r < mask.rows; ++r) {
    const auto* range = frame.range.ptr<float>(r);
    const auto* confidence = has_confidence ? frame.confidence.ptr<float>(r) : nullptr;
    const auto* points = has_points ? frame.points.ptr<cv::Vec3f>(r) : nullptr;
    auto* out = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) {
      const bool usable = std::isfinite(range[c]) && range[c] > 0.0f &&
                          (!points || valid_sensor_point(points[c])) &&
                          (!confidence || confidence[c] >= confidence_threshold);
      out[c] = usable ? 255 : 0;
    }
  }
  return mask;
}

}  // namespace ekfslam::frontend
