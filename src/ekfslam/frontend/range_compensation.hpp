#pragma once
// The detector's image of an active sensor without its own light's falloff [extension;
// docs/method.md, "The amplitude's range falloff"]. A time-of-flight camera lights the scene
// itself, so the amplitude of a return is A ∝ ρ cos θ / d² (albedo ρ, incidence θ, distance
// d along the ray): a textured patch is brighter when near, and across a surface that
// recedes from the camera the amplitude falls steeply. That shading moves with the camera, not
// with the surface, so the detector's extrema and descriptors on it change from frame to
// frame. A · d² depends on the surface alone (ρ cos θ). Colour cameras see passive light: their
// 8-bit images are never compensated.

#include <opencv2/core/mat.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::frontend {

enum class RangeCompensation {
  none,     ///< the amplitude as the sensor gives it (the paper)
  squared,  ///< A · d², d the radial distance of the pixel's return
};

/// The CV_16UC1 amplitude times the squared radial distance of each pixel, rescaled so that
/// its largest value is 65535 (the percentile stretch that follows is scale-free). `range` is
/// CV_32FC1 in metres, `range_type` says whether it is the radial distance or the z depth (then
/// d = z · |K⁻¹ (u, v, 1)|, lens distortion ignored in that factor). A pixel without a valid
/// range (0, negative or not finite) is scaled by the median of the valid pixels' d², so that
/// no edge appears where the range is missing; with no valid range at all the amplitude is
/// returned as it is. Throws InputError for other types or mismatched sizes.
cv::Mat range_compensated_amplitude(const cv::Mat& amplitude, const cv::Mat& range,
                                    camera::RangeType range_type,
                                    const camera::PinholeCamera& camera);

}  // namespace ekfslam::frontend
