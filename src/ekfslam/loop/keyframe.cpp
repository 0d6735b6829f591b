#include "ekfslam/loop/keyframe.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::loop {

CompactDescriptors::CompactDescriptors(const frontend::Descriptors& descriptors,
                                       const std::vector<std::size_t>& rows)
    : kind_(descriptors.kind()), dimension_(descriptors.dimension()) {
  bytes_.reserve(rows.size() * dimension_);
  if (kind_ == frontend::DescriptorKind::binary_hamming) {
    for (const std::size_t r : rows) {
      const std::uint8_t* row = descriptors.byte_row(r);
      bytes_.insert(bytes_.end(), row, row + dimension_);
    }
    return;
  }
  // Bytes already (SIFT: OpenCV saturates its values to 0..255 integers): kept exactly, lo 0
  // and scale 1. Otherwise the range of the values in 256 steps.
  float lo = 0.0f, hi = 0.0f;
  bool first = true, bytes = true;
  for (const std::size_t r : rows) {
    const float* row = descriptors.float_row(r);
    for (std::size_t d = 0; d < dimension_; ++d) {
      lo = first ? row[d] : std::min(lo, row[d]);
      hi = first ? row[d] : std::max(hi, row[d]);
      first = false;
      bytes = bytes && row[d] >= 0.0f && row[d] <= 255.0f && std::nearbyint(row[d]) == row[d];
    }
  }
  if (bytes) {
    lo = 0.0f;
    hi = 255.0f;
  }
  lo_ = lo;
  scale_ = hi > lo ? (hi - lo) / 255.0f : 1.0f;
  for (const std::size_t r : rows) {
    const float* row = descriptors.float_row(r);
    for (std::size_t d = 0; d < dimension_; ++d) {
      const float q = std::round((row[d] - lo_) / scale_);
      bytes_.push_back(static_cast<std::uint8_t>(std::clamp(q, 0.0f, 255.0f)));
    }
  }
}

frontend::Descriptors CompactDescriptors::expand() const {
  frontend::Descriptors out(kind_, dimension_);
  const std::size_t n = size();
  out.reserve(n);
  if (kind_ == frontend::DescriptorKind::binary_hamming) {
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back_bytes(bytes_.data() + i * dimension_);
    }
    return out;
  }
  std::vector<float> row(dimension_);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t d = 0; d < dimension_; ++d) {
      row[d] = lo_ + scale_ * static_cast<float>(bytes_[i * dimension_ + d]);
    }
    out.push_back_floats(row.data());
  }
  return out;
}

std::size_t Keyframe::memory_bytes() const {
  return sizeof(Keyframe) + p_cam.capacity() * sizeof(Eigen::Vector3f) + descriptors.bytes();
}

void Keyframe::release_appearance() {
  std::vector<Eigen::Vector3f>().swap(p_cam);
  descriptors = CompactDescriptors();
}

Keyframe make_keyframe(const frontend::FrameFeatures& features, const core::Pose& T_world_cam,
                       const KeyframeConfig& config) {
  Keyframe kf;
  kf.T_world_cam = T_world_cam;
  const std::size_t n = std::min(features.keypoints.size(), features.descriptors.size());
  std::vector<std::size_t> rows(n);
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  if (n > config.max_keypoints) {
    // The strongest responses; ties by index, so the choice is deterministic.
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return features.keypoints[a].response > features.keypoints[b].response;
    });
    rows.resize(config.max_keypoints);
  }
  kf.p_cam.reserve(rows.size());
  for (const std::size_t r : rows) {
    kf.p_cam.push_back(features.keypoints[r].p_cam.cast<float>());
  }
  kf.descriptors = CompactDescriptors(features.descriptors, rows);
  return kf;
}

bool moved_enough(const core::Pose& T_world_last, const core::Pose& T_world_cam,
                  const KeyframeConfig& config) {
  const double moved_m = (T_world_cam.t - T_world_last.t).norm();
  const double turned = core::rotation_angle_between(T_world_last.q, T_world_cam.q);
  return moved_m >= config.translation_m || turned >= config.rotation_rad;
}

}  // namespace ekfslam::loop
