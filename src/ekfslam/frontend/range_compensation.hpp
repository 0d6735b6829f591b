#pragma once
// The detector's image of an active sensor without its own light's falloff [extension;
// docs/method.md, "The amplitude's range falloff"]. A time-of-flight camera lights the scene
// itself, so the amplitude of a return is A ∝ ρ cos θ / d² (albedo ρ, incidence θ, distance
// d along the ray): a textured patch is brighter when near, and across a surface that
// recedes from the camera the amplitude falls steeply. That shading moves with the camera, not
// with the surface, so the detector's extrema and descriptors on it change from frame to
// frame. A · d² depends on the surface alone (ρ cos θ). Colour cameras see passive light: their
// 8-bit images are never compensated. Some ToF cameras compensate the falloff themselves (the
// SR4000's "convert to grey" output, as in ../shared/data/sr4000_samples, whose amplitude
// rises with the distance): `automatic` measures the falloff's exponent on each frame and
// compensates only an image whose amplitude falls as a raw return's does.

#include <cstddef>
#include <deque>

#include <opencv2/core/mat.hpp>

#include "ekfslam/camera/pinhole_camera.hpp"

namespace ekfslam::frontend {

enum class RangeCompensation {
  none,       ///< the amplitude as the sensor gives it (the paper)
  squared,    ///< A · d², d the radial distance of the pixel's return
  automatic,  ///< squared when the frame's amplitude falls with the distance (see below)
};

/// A raw return's amplitude falls as d⁻² (the exponent is −2 up to the scene's own trend, e.g.
/// far surfaces seen at grazing incidence: −3 on the simulated loops); a compensated one is
/// flat (0 up to the scene: +0.9…+1.3 on the SR4000 samples). `automatic` compensates a frame
/// whose measured exponent is below the midpoint of the two.
inline constexpr double kRawFalloffBelow = -1.0;

/// The exponent β of A ∝ d^β: the least-squares slope of log A on log d over the pixels with
/// a valid range and a positive amplitude (d as in range_compensated_amplitude), every other
/// row and column. NaN when it cannot be told: fewer than 100 such pixels, or distances too alike
/// (the standard deviation of log d below 0.1, e.g. a wall seen head-on, where compensating would
/// change little).
[[nodiscard]] double amplitude_falloff_exponent(const cv::Mat& amplitude, const cv::Mat& range,
                                                camera::RangeType range_type,
                                                const camera::PinholeCamera& camera);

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

/// The automatic choice over a sequence. A sensor compensates its falloff or it does not, but
/// one frame's exponent can land near the midpoint (a close wall whose shading hides the
/// falloff: −0.97 on 2 of the 241 frames of stress-fastturn, against a median of −2.85), and a
/// choice that flips between two frames hands VRO two differently shaded images. So the choice
/// follows the median of the last `window` measured exponents (15: 1.5 s at 10 frames/s; NaN
/// ones are skipped); until one is measured, nothing is compensated.
class FalloffVote {
 public:
  explicit FalloffVote(std::size_t window = 15);
  /// Adds a frame's exponent (NaN: not measured) and says whether to compensate that frame.
  [[nodiscard]] bool compensate(double exponent);

 private:
  std::deque<double> recent_;
  std::size_t window_;
};

}  // namespace ekfslam::frontend
