#pragma once
// Which pixels of a frame carry a usable 3-D measurement: the checks feature extraction
// (SPEC §2.2) and the OpenCV baselines share.

#include <opencv2/core/mat.hpp>

#include "ekfslam/io/frame.hpp"

namespace ekfslam::frontend {

/// Throws InputError (message prefixed by `who`) for a malformed frame: no intensity, an
/// intensity that is not CV_8UC1 or CV_16UC1, or range / confidence / points of the wrong
/// type or size. Malformed frames break the reader's contract: they are not run-time outcomes.
void validate_frame(const io::Frame& frame, const char* who);

/// `min_confidence_ratio` · the largest finite confidence of the frame (SPEC §2.2), or 0 when
/// the frame has no confidence image.
float confidence_threshold(const io::Frame& frame, double min_confidence_ratio);

/// A sensor 3-D point that is finite and in front of the camera.
bool valid_sensor_point(const cv::Vec3f& p);

/// CV_8UC1: 255 where the range is valid (finite, > 0), the sensor point (if the frame has
/// them) is valid and the confidence (if any) is at least `confidence_threshold`; else 0.
cv::Mat usable_pixel_mask(const io::Frame& frame, float confidence_threshold);

}  // namespace ekfslam::frontend
