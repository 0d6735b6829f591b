#pragma once
// A keypoint's range at its subpixel position [choice; SPEC §2.2 says "back-project", not
// where the range is read; docs/method.md]. The detector places a keypoint between pixel
// centres; the range image (or the sensor's point image) has one value per pixel. `nearest`
// reads the pixel the keypoint rounds to, whose value belongs to a ray up to half a pixel
// away: on a surface seen at a grazing angle the range changes by centimetres per pixel
// (3.7 cm at 3 m on a floor seen at 20° by a 176-pixel-wide SR4000), and the keypoint's 3-D
// point is off by up to half of it, in VRO and in the landmark it initializes alike.
// `bilinear` interpolates the four pixels around the keypoint — when all four are valid and
// their ranges within max_spread_sigmas · σ_range of each other; across a depth edge it falls
// back to the nearest pixel, whose value at least belongs to one surface.

#include <optional>

#include <opencv2/core/mat.hpp>

#include "ekfslam/core/types.hpp"

namespace ekfslam::frontend {

enum class RangeSampling { nearest, bilinear };

struct RangeSamplingConfig {
  RangeSampling mode = RangeSampling::nearest;
  double max_spread_sigmas = 6.0;  ///< bilinear: the four ranges' max − min, in σ_range
};

/// What the range image (and the sensor's points) give at a subpixel position.
struct RangeSample {
  double range = 0.0;
  std::optional<Vec3> sensor_point;  ///< when `points` is not empty
  bool interpolated = false;         ///< false: the nearest pixel's values
};

/// The range (CV_32FC1) and, when `points` (CV_32FC3) is not empty, the sensor's point at
/// `pixel` (pixel centres at integers), from the nearest pixel (u, v) — which the caller has
/// checked valid — or interpolated as the header says. `sigma_range_m` is σ_range at the
/// nearest pixel's range.
RangeSample sample_range(const cv::Mat& range, const cv::Mat& points, const Vec2& pixel, int u,
                         int v, double sigma_range_m, const RangeSamplingConfig& config);

}  // namespace ekfslam::frontend
