#pragma once
// Feature extraction on the intensity image (SPEC §2.1–2.2): OpenCV SIFT (default) or ORB,
// keypoints without a valid 3-D point or with low confidence dropped, the rest
// back-projected. OpenCV stays inside this module; callers see frontend::FrameFeatures.

#include <limits>
#include <memory>

#include <opencv2/core/mat.hpp>

namespace cv {
class Feature2D;
}

#include "ekfslam/camera/point_noise.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/frontend/range_compensation.hpp"
#include "ekfslam/frontend/range_sampling.hpp"
#include "ekfslam/io/frame.hpp"

namespace ekfslam::frontend {

enum class FeatureType { sift, orb };

/// How a 16-bit amplitude image becomes the 8-bit image the detector sees: optionally
/// without the sensor's own light's range falloff (range_compensation.hpp), then a percentile
/// stretch of the valid pixels, v8 = 255 · clamp((v − lo) / (hi − lo), 0, 1)^(1/gamma),
/// lo/hi the low/high percentiles. 8-bit images pass through unchanged.
struct IntensityMapping {
  double low_percentile = 1.0;    ///< in [0, 100)
  double high_percentile = 99.0;  ///< in (low, 100]
  double gamma = 1.0;             ///< > 0; > 1 brightens dark regions
  /// Applied by the frame's overload of to_detector_image, to 16-bit amplitude only.
  RangeCompensation range_compensation = RangeCompensation::automatic;
};

struct FeatureConfig {
  FeatureType type = FeatureType::sift;
  int max_features = 0;  ///< 0 = detector default (unlimited for SIFT, 500 ORB)
  /// [extension] SIFT's keypoint budget per 1000 pixels of the image a pass detects on: a
  /// pass describes about this many (its strongest; with max_features, the smaller of the
  /// two), so a frame's cost stays bounded per pixel. 6 = 152 at 176×144, 460 on the
  /// 320×240 detection of a VGA image. 0 = no budget (the default and the paper): a budget
  /// of 6 brings the 176×144 step back above 100 frames/s on raw ToF amplitudes and gains
  /// on Table I, but loses at low frame rates (docs/method.md, "The keypoint budget").
  double max_keypoints_per_kilopixel = 0.0;
  double min_confidence_ratio = 0.5;      ///< drop keypoints below this · max confidence (§2.2)
  double sift_contrast_threshold = 0.04;  ///< OpenCV's default
  double sift_edge_threshold = 10.0;      ///< OpenCV's default
  int sift_octave_layers = 3;             ///< OpenCV's default
  IntensityMapping intensity;
  /// Images wider than this are downscaled (INTER_AREA) for the detector, keypoints mapped
  /// back to full-resolution pixels; 0 = never. SIFT doubles its input, so 320 px loses
  /// little: at 640×480 (7-Scenes) it cut VRO from ~80 to ~20 ms per frame at the same
  /// ATE/RPE. SR4000-sized images (176 px) are not touched.
  int detection_max_width = 320;
  /// [extension] Adaptive detection (docs/method.md): a frame with fewer usable keypoints
  /// than this is detected again, first at full resolution (when detection_max_width
  /// downscaled it), then (SIFT) at full resolution with the contrast threshold divided by
  /// adaptive_contrast_divisor; the pass with the most usable keypoints is kept. 0 = one
  /// pass (the paper). 50 = the map's target size (SPEC §6): a frame that cannot refill the
  /// map is a low-texture frame; textured SR4000 frames give 60–90, 7-Scenes' 110–600 at
  /// 320 px, so only frames short of texture pay for a second pass.
  int min_keypoints = 50;
  double adaptive_contrast_divisor = 4.0;
  /// Detect only where the range is valid and the confidence passes min_confidence_ratio:
  /// keypoints that would be dropped are then never described (the drop counters count
  /// only what the mask could not exclude: sensor points that are invalid, back-projection
  /// failures, keypoints whose rounded pixel lies on a masked border).
  bool mask_unusable_pixels = true;
  /// [extension] Drop keypoints on a depth discontinuity (depth_edge.hpp): a pixel within
  /// this radius has no valid range or a range that differs from the keypoint's by more than
  /// depth_edge_sigmas · σ_range (point_noise). 0 = keep them (the paper, and the default:
  /// radius 1 and 2 were neutral on the simulated loops and on 7-Scenes, docs/real_data.md).
  int depth_edge_radius_px = 0;
  double depth_edge_sigmas = 6.0;
  /// Where a keypoint's range is read: its nearest pixel, or interpolated at its subpixel
  /// position (range_sampling.hpp).
  RangeSamplingConfig range_sampling;
  /// Noise of a keypoint's 3-D point (its p_cam_covariance).
  camera::PointNoiseConfig point_noise;
};

/// How many keypoints SIFT may describe on a detector image of `pixels` pixels: the smaller
/// of max_features and max_keypoints_per_kilopixel · pixels / 1000 (at least 1), each when
/// set; 0 = no limit (OpenCV's convention). Counted among the usable pixels (the extractor
/// asks OpenCV for the budget divided by the mask's usable fraction, since OpenCV keeps its
/// strongest before it applies the mask).
[[nodiscard]] int sift_keypoint_budget(const FeatureConfig& config, double pixels);

/// Maps a CV_8UC1 or CV_16UC1 intensity image to CV_8UC1 for the detector (see
/// IntensityMapping; its range_compensation needs the frame's range, so this overload ignores
/// it). Throws InputError for other types.
cv::Mat to_detector_image(const cv::Mat& intensity, const IntensityMapping& mapping);

/// The image the detector sees for a frame, and how it was made.
struct DetectorImage {
  cv::Mat image;  ///< CV_8UC1
  bool range_compensated = false;
  /// amplitude_falloff_exponent, measured in the automatic mode (else NaN).
  double falloff_exponent = std::numeric_limits<double>::quiet_NaN();
};

/// The image the detector sees for `frame`: its 16-bit amplitude range-compensated when the
/// mapping says so and the frame has a range image, then mapped as above. `automatic` asks
/// `vote` with the frame's measured falloff exponent, or without a vote (one frame alone)
/// compensates when the exponent is below kRawFalloffBelow.
[[nodiscard]] DetectorImage detector_image(const io::Frame& frame, const IntensityMapping& mapping,
                                           FalloffVote* vote = nullptr);
/// detector_image(frame, mapping).image.
cv::Mat to_detector_image(const io::Frame& frame, const IntensityMapping& mapping);

class FeatureExtractor {
 public:
  /// Throws ConfigError on an invalid configuration.
  explicit FeatureExtractor(const FeatureConfig& config);
  ~FeatureExtractor();
  FeatureExtractor(FeatureExtractor&&) noexcept;
  FeatureExtractor& operator=(FeatureExtractor&&) noexcept;

  /// Detects, describes, filters and back-projects. A blank or saturated image gives an
  /// empty result, never an exception. The 3-D point of a keypoint is the frame's sensor
  /// point at the nearest pixel when the frame has them, else the camera model's
  /// back-projection of the keypoint at the range image's value at the nearest pixel.
  /// A pixel with no valid range or sensor point counts as dropped_invalid_range even when
  /// its confidence is low too. Throws InputError for a malformed frame (no intensity, or
  /// range / confidence / points of the wrong type or size). Not const: the automatic range
  /// compensation (IntensityMapping) decides over the frames extracted so far.
  FrameFeatures extract(const io::Frame& frame);

  const FeatureConfig& config() const { return config_; }

 private:
  struct Detector;
  /// One detector run on the (possibly downscaled) detector image, filtered and
  /// back-projected.
  FrameFeatures extract_pass(const io::Frame& frame, const cv::Mat& image, const cv::Mat& mask,
                             float confidence_threshold, double scale, bool sensitive) const;
  FeatureConfig config_;
  std::unique_ptr<Detector> detector_;
  FalloffVote falloff_vote_;
};

struct MatchConfig {
  double ratio = 0.8;        ///< Lowe's ratio: best < ratio · second best (SPEC §2.3)
  bool mutual_check = true;  ///< keep only pairs that are each other's nearest neighbour
};

/// Nearest-neighbour matching of previous ↔ current descriptors with Lowe's ratio test and
/// the mutual check. Sorted by `current`. The ratio test is on each previous descriptor's
/// two nearest current ones; the mutual check keeps a pair only if the current descriptor's
/// nearest previous one is the same. Empty inputs give no matches; descriptors of different
/// kinds or dimensions throw std::invalid_argument; a ratio outside (0, 1] throws ConfigError.
std::vector<Match> match_descriptors(const Descriptors& previous, const Descriptors& current,
                                     const MatchConfig& config);

}  // namespace ekfslam::frontend
