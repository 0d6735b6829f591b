#pragma once
// Map management (SPEC §6): which features to remove, and which new ones to initialize.
//
// Removal: a feature whose observed / predicted-visible ratio is below min_observed_ratio is
// obsolete, judged once it was predicted visible at least min_predictions_to_judge times.
// [choice] A feature that has left the view (not predicted visible for max_steps_out_of_view
// consecutive steps) is removed too: the map is the local map of what the camera sees, so
// new features replace the ones left behind and the state stays bounded. Without this, a
// map of 50 features left behind would stop all additions and the EKF would run on VRO alone.
//
// Addition: when fewer than target_features are tracked, up to target − tracked new ones are
// drawn from the candidates (the frame's VRO inliers not already in the map) at random,
// without replacement, by roulette wheel: each draw picks a remaining candidate with
// probability proportional to its weight
//
//   w = exp(−d² / (2σ²)),  d = |z − c|,  c = ((W − 1) / 2, (H − 1) / 2),
//   σ = ½ · (half the image diagonal) = √(W² + H²) / 4,
//
// a Gaussian kernel centred on the image centre whose σ puts the image corners at 2σ
// (w = e⁻² ≈ 0.135 there). Pixel centres are integers, so the image spans
// [−0.5, W − 0.5] × [−0.5, H − 0.5] and c is its centre. Features near the centre stay in
// view longer.

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/core/random.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

struct MapManagementConfig {
  double min_observed_ratio = 0.5;   ///< obsolete iff observed / predicted < this
  int min_predictions_to_judge = 3;  ///< judged once predicted visible this many times
  int max_steps_out_of_view = 3;     ///< removed after this many steps out of view in a row
  std::size_t target_features = 50;  ///< add new ones while fewer are tracked, up to this
};

/// Throws ConfigError naming the field when a value is out of range:
/// 0 ≤ min_observed_ratio ≤ 1, min_predictions_to_judge ≥ 1, max_steps_out_of_view ≥ 1,
/// target_features ≥ 1.
void validate(const MapManagementConfig& config);

/// Whether one feature is obsolete (see the header comment).
bool is_obsolete(const FeatureInfo& feature, const MapManagementConfig& config = {});

/// Indices (ascending) of the obsolete features, e.g. for remove_features().
std::vector<std::size_t> obsolete_features(std::span<const FeatureInfo> features,
                                           const MapManagementConfig& config = {});
std::vector<std::size_t> obsolete_features(const EkfState& state,
                                           const MapManagementConfig& config = {});

/// How many new features to initialize: target − tracked when tracked < target, else 0.
std::size_t features_wanted(std::size_t tracked, const MapManagementConfig& config = {});

/// σ of the centre kernel: √(W² + H²) / 4 [px]. Throws std::invalid_argument unless
/// width, height > 0.
double centre_kernel_sigma(int width, int height);

/// The kernel weight w = exp(−d² / (2σ²)) of a pixel (1 at the centre, e⁻² at the corners).
/// Throws std::invalid_argument unless width, height > 0.
double centre_weight(const Vec2& pixel, int width, int height);

/// Draws min(wanted, candidates.size()) distinct candidate indices by the weighted roulette
/// wheel of the header comment, in the order drawn; `wanted` = features_wanted(...). Each
/// draw takes one rng.uniform(). Candidates whose weights all underflow to 0 (far outside
/// the image) are drawn uniformly. Throws std::invalid_argument unless width, height > 0 or
/// if a candidate pixel is not finite.
std::vector<std::size_t> select_new_features(std::span<const Vec2> candidates, int width,
                                             int height, std::size_t wanted,
                                             core::RandomSource& rng);

}  // namespace ekfslam::filter
