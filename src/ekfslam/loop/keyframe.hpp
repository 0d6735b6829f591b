#pragma once
// A keyframe of ekf-fr-lc (docs/loop_closure.md): a node of the pose graph. It keeps, compactly,
// what loop detection needs of one frame: the filter's online pose, the 3-D points of the
// frame's keypoints in the camera frame (from the range image, as VRO uses them) and their
// descriptors quantized to one byte per value, at most KeyframeConfig::max_keypoints of them.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/frontend/features.hpp"
#include "ekfslam/loop/loop_config.hpp"

namespace ekfslam::loop {

/// Descriptors stored in one byte per value: float rows as lo + scale · byte, one lo and one
/// scale per keyframe (the range of its values; an error of at most scale / 2 per value).
/// Float rows whose values are all integers in 0..255 — SIFT's, which OpenCV saturates to
/// bytes — are stored with lo 0 and scale 1, exactly. Binary rows as they are.
class CompactDescriptors {
 public:
  CompactDescriptors() = default;
  /// Rows `rows` of `descriptors`, in that order.
  CompactDescriptors(const frontend::Descriptors& descriptors,
                     const std::vector<std::size_t>& rows);

  std::size_t size() const { return dimension_ == 0 ? 0 : bytes_.size() / dimension_; }
  /// Back to the matcher's form (frontend::match_descriptors).
  frontend::Descriptors expand() const;
  std::size_t bytes() const { return bytes_.size(); }

 private:
  frontend::DescriptorKind kind_ = frontend::DescriptorKind::float_l2;
  std::size_t dimension_ = 0;
  float lo_ = 0.0f;
  float scale_ = 1.0f;
  std::vector<std::uint8_t> bytes_;
};

struct Keyframe {
  std::size_t id = 0;    ///< its node in the pose graph
  std::size_t step = 0;  ///< index of its step in the run
  double timestamp = 0.0;
  std::size_t process = 0;             ///< the filter process that estimated it
  core::Pose T_world_cam;              ///< online: the filter's pose, before any correction
  std::vector<Eigen::Vector3f> p_cam;  ///< keypoints' points [m], camera frame
  CompactDescriptors descriptors;      ///< row i describes p_cam[i]

  /// Heap bytes held (points and descriptors), plus the struct.
  std::size_t memory_bytes() const;
  /// Whether it still holds its keypoints (a revisit's are released: loop_closure.hpp).
  bool has_appearance() const { return !p_cam.empty(); }
  /// Releases the points and descriptors: the keyframe stays a pose in the graph.
  void release_appearance();
};

/// A keyframe of `features` (the strongest max_keypoints keypoints); id, step and process set
/// by the caller.
Keyframe make_keyframe(const frontend::FrameFeatures& features, const core::Pose& T_world_cam,
                       const KeyframeConfig& config);

/// Whether the camera at `T_world_cam` has moved far enough from the last keyframe at
/// `T_world_last` (translation or rotation threshold) for a new one.
[[nodiscard]] bool moved_enough(const core::Pose& T_world_last, const core::Pose& T_world_cam,
                                const KeyframeConfig& config);

}  // namespace ekfslam::loop
