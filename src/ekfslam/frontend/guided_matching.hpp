#pragma once
// Guided matching (docs/method.md, "Guided retry"): each reference keypoint is matched only
// against the current keypoints near the pixel where a motion prior predicts it, so that a
// descriptor that is ambiguous over the whole image can still be matched within its window.
// The VRO's 3-D RANSAC verifies the matches (visual_range_odometry.cpp).

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/pose.hpp"
#include "ekfslam/frontend/features.hpp"

namespace ekfslam::frontend {

struct GuidedMatchConfig {
  double radius_px = 20.0;  ///< search radius around each predicted pixel, > 0
  double ratio = 0.8;       ///< Lowe's ratio among the window's candidates, in (0, 1]
};

/// Where a reference keypoint should appear in the current frame.
struct PixelPrediction {
  std::size_t previous = 0;   ///< index of the reference keypoint (and its descriptor)
  Vec2 pixel = Vec2::Zero();  ///< predicted pixel in the current frame
};

/// The predicted pixel of every reference keypoint under the motion T_prev_cur (the pose of
/// the current camera in the reference camera's frame): its 3-D point moved into the current
/// frame, T_prev_cur⁻¹ · p, and projected with `camera`. Keypoints whose moved point does not
/// project (behind the camera, past the distortion's fold) get no prediction; a predicted
/// pixel may lie outside the image.
[[nodiscard]] std::vector<PixelPrediction> predict_pixels(std::span<const Keypoint> reference,
                                                          const core::Pose& T_prev_cur,
                                                          const camera::PinholeCamera& camera);

/// The search radius that is `fraction` of the image diagonal of `camera` [px].
[[nodiscard]] double radius_from_diagonal(const camera::PinholeCamera& camera, double fraction);

/// Windowed matching. For each prediction, the current keypoints within radius_px of its
/// pixel (Euclidean, inclusive) are its candidates; the nearest candidate descriptor is
/// accepted when its distance is below ratio · the second nearest candidate's (a lone
/// candidate passes: RANSAC verifies). Then one to one: a current keypoint accepted by
/// several references keeps the one with the smallest descriptor distance (on a tie, the
/// lower reference index). Sorted by `current`. `previous` holds the reference
/// descriptors (indexed by PixelPrediction::previous), `current` one row per current
/// keypoint. Throws ConfigError for a radius ≤ 0 or a ratio outside (0, 1],
/// std::invalid_argument when the descriptor layouts differ or `current` does not have one
/// row per keypoint, std::out_of_range for a prediction's index outside `previous`.
[[nodiscard]] std::vector<Match> match_guided(std::span<const PixelPrediction> predictions,
                                              const Descriptors& previous,
                                              std::span<const Keypoint> current_keypoints,
                                              const Descriptors& current,
                                              const GuidedMatchConfig& config);

}  // namespace ekfslam::frontend
