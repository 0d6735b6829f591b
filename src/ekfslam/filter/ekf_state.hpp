#pragma once
// The EKF-SLAM state (SPEC §3): data only. The operations on it live in
// state_operations.hpp (predict, add/remove features, quaternion renormalization),
// ekf_update.hpp (observation prediction and updates) and covariance_health.hpp.
//
//   x = [r (3); q (4); f_1 (3); …; f_m (3)]
//
// r, q: the camera pose in the world (T_world_cam, q Hamilton [w, x, y, z]); f_i: feature i,
// a point in the world. P is the full (7 + 3m)² covariance. features[i] is the bookkeeping of
// f_i; the three always stay aligned (x.size() == P.rows() == 7 + 3 · features.size()).
//
// [extension] A robocentric state (ekf.frame: robocentric, docs/method.md) is expressed in a
// frame that moves to the camera before every step (reanchor()), and carries one more block
// after the features, the origin o = [r_o; q_o]: that frame's pose in the frame of the
// process's first camera (T_start_frame), so that what the map learns about where earlier
// frames were is kept: x = [r; q; f_1; …; f_m; r_o; q_o], 7 + 3m + 7 entries.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::filter {

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat27 = Eigen::Matrix<double, 2, 7>;
using Mat37 = Eigen::Matrix<double, 3, 7>;
using Mat73 = Eigen::Matrix<double, 7, 3>;

/// Offsets into x.
inline constexpr Eigen::Index kPoseSize = 7;        ///< [r; q]
inline constexpr Eigen::Index kPositionOffset = 0;  ///< r
inline constexpr Eigen::Index kQuatOffset = 3;      ///< q
inline constexpr Eigen::Index kFeatureSize = 3;

/// Index of feature i's first coordinate in x.
constexpr Eigen::Index feature_offset(std::size_t i) {
  return kPoseSize + kFeatureSize * static_cast<Eigen::Index>(i);
}

/// The pose [r; q] stored in a state vector, and back.
inline core::Pose pose_of(const VecX& x) {
  return core::Pose{x.segment<3>(kPositionOffset), x.segment<4>(kQuatOffset)};
}
inline Vec7 to_vector(const core::Pose& T) {
  Vec7 v;
  v << T.t, T.q;
  return v;
}
inline core::Pose pose_from_vector(const Vec7& v) {
  return core::Pose{v.head<3>(), v.tail<4>()};
}

/// The origin block's size (robocentric states only, see above).
inline constexpr Eigen::Index kOriginSize = 7;

/// Feature i's world point in a state vector.
inline Vec3 feature_of(const VecX& x, std::size_t i) {
  return x.segment<3>(feature_offset(i));
}

/// Per-feature bookkeeping (SPEC §5, §6). The map is emptied at every filter reset, so a
/// feature's counters all belong to the current filter process.
struct FeatureInfo {
  std::uint64_t id = 0;             ///< unique within a run, assigned by add_feature()
  std::size_t descriptor_ref = 0;   ///< opaque to the filter (e.g. a descriptor-store row)
  int times_predicted_visible = 0;  ///< SPEC §6: predicted inside the image
  int times_observed = 0;           ///< SPEC §6: matched and used as an inlier
  int steps_tracked = 0;            ///< SPEC §5: p, the steps with a recorded NIS
  double nis_sum = 0.0;             ///< Σ of its prior NIS over those steps
  double last_nis = 0.0;            ///< the most recent one

  int steps_out_of_view = 0;  ///< consecutive steps not predicted visible (SPEC §6)

  void record_predicted_visible() {
    ++times_predicted_visible;
    steps_out_of_view = 0;
  }
  void record_out_of_view() { ++steps_out_of_view; }
  /// An inlier at this step, with its NIS from the prior prediction (SPEC §5).
  void record_inlier(double prior_nis) {
    ++times_observed;
    ++steps_tracked;
    nis_sum += prior_nis;
    last_nis = prior_nis;
  }
  /// ε̄ = (1/p) Σ ε over the steps tracked; 0 before the first.
  double mean_nis() const { return steps_tracked > 0 ? nis_sum / steps_tracked : 0.0; }
  /// observed / predicted visible; 1 before the first prediction.
  double observed_ratio() const {
    return times_predicted_visible > 0
               ? static_cast<double>(times_observed) / times_predicted_visible
               : 1.0;
  }
};

struct EkfState {
  VecX x;                             ///< [r; q; f_1; …; f_m]
  MatX P;                             ///< full covariance of x
  std::vector<FeatureInfo> features;  ///< bookkeeping of f_1 … f_m
  std::uint64_t next_feature_id = 0;  ///< the id the next added feature receives
  bool has_origin = false;            ///< robocentric: x ends with the origin block

  std::size_t feature_count() const { return features.size(); }
  /// The origin block's first entry (right after the features); valid iff has_origin.
  Eigen::Index origin_offset() const { return feature_offset(features.size()); }
  /// The dimension x and P must have: 7 + 3m (+ 7 with the origin).
  Eigen::Index expected_dimension() const {
    return feature_offset(features.size()) + (has_origin ? kOriginSize : 0);
  }
  /// T_start_frame (robocentric); the identity for a world-frame state.
  core::Pose origin() const {
    return has_origin ? pose_from_vector(x.segment<kOriginSize>(origin_offset())) : core::Pose{};
  }
  Eigen::Index dimension() const { return x.size(); }
  core::Pose T_world_cam() const { return pose_of(x); }
  Vec3 p_world_feature(std::size_t i) const { return feature_of(x, i); }
};

/// A state with no features: x = [r; q] of T_world_cam, P = P_pose (SPEC §3: P_0|0 is
/// diagonal with the VRO pose-change variances). next_feature_id carries over ids across
/// filter processes when given.
EkfState make_initial_state(const core::Pose& T_world_cam, const Mat7& P_pose,
                            std::uint64_t next_feature_id = 0);

/// A robocentric state with no features: the pose the identity with covariance P_pose, the
/// origin the identity too (the frame is the process's first camera) and exact.
EkfState make_robocentric_state(const Mat7& P_pose, std::uint64_t next_feature_id = 0);

}  // namespace ekfslam::filter
