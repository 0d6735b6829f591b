#pragma once
// The features of one frame in ekfslam's own types (no OpenCV here: the filter uses them).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::frontend {

/// How descriptors compare: SIFT by Euclidean distance of float vectors, ORB by the
/// Hamming distance of bit strings.
enum class DescriptorKind { float_l2, binary_hamming };

/// A row-major set of descriptors, one row per keypoint. Mixing kinds or dimensions, or a
/// row index out of range, is a caller bug: std::invalid_argument / std::out_of_range.
class Descriptors {
 public:
  Descriptors() = default;
  /// `dimension` is floats per row (float_l2) or bytes per row (binary_hamming).
  Descriptors(DescriptorKind kind, std::size_t dimension) : kind_(kind), dimension_(dimension) {}

  DescriptorKind kind() const { return kind_; }
  std::size_t dimension() const { return dimension_; }
  std::size_t size() const;
  bool empty() const { return size() == 0; }

  /// Reserves room for `rows` rows (no reallocation while appending up to that many).
  void reserve(std::size_t rows);
  /// Removes every row; kind and dimension stay.
  void clear();
  /// Appends row `i` of `other` (same kind and dimension).
  void push_back(const Descriptors& other, std::size_t i);
  /// Appends a float row (float_l2) of `dimension()` values.
  void push_back_floats(const float* row);
  /// Appends a binary row (binary_hamming) of `dimension()` bytes.
  void push_back_bytes(const std::uint8_t* row);
  /// Removes every row whose `keep[i]` is false.
  void filter(const std::vector<bool>& keep);

  /// Distance between row `i` of this set and row `j` of `other`: L2 for float_l2, the
  /// number of differing bits for binary_hamming.
  double distance(std::size_t i, const Descriptors& other, std::size_t j) const;

  const float* float_row(std::size_t i) const { return floats_.data() + i * dimension_; }
  const std::uint8_t* byte_row(std::size_t i) const { return bytes_.data() + i * dimension_; }

 private:
  DescriptorKind kind_ = DescriptorKind::float_l2;
  std::size_t dimension_ = 0;
  std::vector<float> floats_;
  std::vector<std::uint8_t> bytes_;
};

/// A keypoint that survived filtering: its pixel, its camera-frame 3-D point and the
/// detector's attributes.
struct Keypoint {
  Vec2 pixel = Vec2::Zero();  ///< (u, v), pixel centres at integers
  Vec3 p_cam = Vec3::Zero();  ///< metres, camera frame (x right, y down, z forward)
  /// Measurement covariance of p_cam (camera/point_noise.hpp: pixel and range noise).
  Mat3 p_cam_covariance = Mat3::Identity();
  double range = 0.0;  ///< the range image's value at the pixel (metres)
  float response = 0.0f;
  float size = 0.0f;
  float angle = 0.0f;
  int octave = 0;
};

/// Everything feature extraction learns from one frame.
struct FrameFeatures {
  std::vector<Keypoint> keypoints;
  Descriptors descriptors;  ///< one row per keypoint, same order
  /// The camera model of the image the keypoints were found in (FeatureExtractor::extract
  /// sets it; features made elsewhere may have none). VRO's guided retry projects with it.
  std::optional<camera::PinholeCamera> camera;
  // Diagnostics for the run log.
  std::size_t detected = 0;                ///< keypoints the detector returned
  std::size_t dropped_invalid_range = 0;   ///< no valid 3-D point under the keypoint
  std::size_t dropped_low_confidence = 0;  ///< confidence below the threshold (SPEC §2.2)
  std::size_t dropped_depth_edge = 0;      ///< on a depth discontinuity (depth_edge.hpp)
  int detection_passes = 0;  ///< detector runs (FeatureConfig::min_keypoints: up to 3)
  /// The detector saw the amplitude range-compensated (range_compensation.hpp), and the
  /// falloff exponent measured for the automatic choice (NaN when not measured).
  bool range_compensated = false;
  double amplitude_falloff = std::numeric_limits<double>::quiet_NaN();
};

/// Index pairs (previous, current) of matched keypoints.
struct Match {
  std::size_t previous = 0;
  std::size_t current = 0;
  double distance = 0.0;
};

}  // namespace ekfslam::frontend
