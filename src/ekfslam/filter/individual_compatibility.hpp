#pragma once
// Individually compatible matches (SPEC §4.B): for every map feature, its predicted pixel ĥ_i
// and innovation covariance S_i at the prior, whether it is predicted visible, and the best
// descriptor match among the current keypoints inside its search ellipse
//
//   (z − ĥ_i)ᵀ S_i⁻¹ (z − ĥ_i) < χ²₂(gate_probability)      (0.99 → 9.21)
//
// below a descriptor-distance limit. Each keypoint is the match of at most one feature: a
// keypoint claimed by two features goes to the one with the smaller descriptor distance (ties:
// the lower feature index) and the other feature has no ICM at this step — its second best is
// not taken, since a keypoint that matches two map features better than anything else points
// to an ambiguous (repeated or duplicated) feature, and a wrong association there costs more
// than a missed one.
//
// Cost: one 2×2 prediction per feature (O(1) in the map size), then a bounding-box test of
// every keypoint against the ellipse's box (±√(g S_uu), ±√(g S_vv)), the exact ellipse test
// only inside the box, and descriptor distances only inside the ellipse (L2 distances stop
// early once past the best so far).

#include <cstddef>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/frontend/features.hpp"

namespace ekfslam::filter {

struct IndividualCompatibilityConfig {
  double gate_probability = 0.99;                 ///< χ²₂ quantile of the search ellipse (9.21)
  double max_descriptor_distance_l2 = 250.0;      ///< SIFT (OpenCV's scale, rows of norm 512)
  double max_descriptor_distance_hamming = 64.0;  ///< ORB, bits
  double image_margin_px = 0.0;                   ///< ĥ must lie this far inside the image
};

/// A feature predicted visible: it projects, in front of the camera, inside the image.
struct PredictedFeature {
  std::size_t feature = 0;          ///< index into state.features
  PredictedObservation prediction;  ///< ĥ and S at the prior (the search ellipse)
};

/// An individually compatible match: feature ↔ keypoint, with the prior quantities the
/// consistency test of SPEC §5 needs.
struct IndividuallyCompatibleMatch {
  std::size_t feature = 0;           ///< index into state.features
  std::size_t keypoint = 0;          ///< index into frame.keypoints
  Vec2 pixel = Vec2::Zero();         ///< z, the keypoint's pixel
  PredictedObservation prior;        ///< ĥ_k|k−1 and S_k|k−1
  double prior_nis = 0.0;            ///< (z − ĥ)ᵀ S⁻¹ (z − ĥ)
  double descriptor_distance = 0.0;  ///< L2 or Hamming, as the descriptors' kind
};

struct IndividualCompatibilityResult {
  /// Every predicted-visible feature, in increasing feature order (the caller records
  /// FeatureInfo::record_predicted_visible() for these).
  std::vector<PredictedFeature> predicted_visible;
  /// The ICMs, in increasing feature order; no keypoint appears twice.
  std::vector<IndividuallyCompatibleMatch> matches;
  /// Features whose best keypoint went to another feature with a smaller distance.
  std::size_t lost_contested = 0;
};

/// The predicted-visible features and the ICMs of SPEC §4.B. `map_descriptors` row i is the
/// descriptor of state feature i. Throws std::invalid_argument when map_descriptors does not
/// have one row per feature, frame.descriptors not one per keypoint, the two descriptor sets
/// differ in kind or dimension (both non-empty), or gate_probability is not in (0, 1).
IndividualCompatibilityResult find_individually_compatible_matches(
    const EkfState& state, const frontend::Descriptors& map_descriptors,
    const frontend::FrameFeatures& frame, const camera::PinholeCamera& camera,
    const IndividualCompatibilityConfig& config, const UpdateConfig& update_config);

}  // namespace ekfslam::filter
