#pragma once
// Information counted twice (issue "a map the filter can trust", candidate 2; docs/method.md,
// "the odometry's shared information"). The VRO increment u_{k−1} is fitted to the keypoint
// pairs of frames k−1 and k, and the map observations at steps k−1 and k (and the features
// initialized at k−1) use many of the same keypoints: the EKF takes the prediction's error as
// independent of the observations' and so counts those keypoints' information twice.
//
// To first order each of VRO's n inliers contributes an equal share of its information
// (its covariance is the bootstrap of those inliers, SPEC §2.6). If m of them are keypoints
// of frame k−1 that the map used (an observation of a feature, or the point a new feature was
// initialized from), only the n − m others are independent of the map, and the odometry is
// given the information of those alone:
//   Q' = Q · n / max(n − m, 3),
// 3 being the minimal sample that determines a motion (the 3-point fit). m = 0 (no map
// keypoint among the inliers) leaves Q unchanged.

#include <cstddef>
#include <vector>

#include "ekfslam/frontend/features.hpp"

namespace ekfslam::pipeline {

/// How the prediction treats the information it shares with the map's observations.
enum class SharedOdometry {
  ignore,   ///< SPEC §4.B: Q is VRO's covariance as it is
  inflate,  ///< [extension] Q scaled by n / max(n − m, 3) (above)
};

/// The fewest independent inliers the inflation assumes: the 3-point fit's sample.
inline constexpr std::size_t kMinIndependentInliers = 3;

/// n / max(n − m, 3) for VRO's `inliers` (previous = keypoint of frame k−1), m of them with
/// reference_in_map[previous] true (indices beyond it count as not in the map); 1 when
/// there are no inliers.
[[nodiscard]] double shared_odometry_inflation(const std::vector<frontend::Match>& inliers,
                                               const std::vector<bool>& reference_in_map);

}  // namespace ekfslam::pipeline
