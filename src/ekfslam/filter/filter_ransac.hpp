#pragma once
// 3-point RANSAC inside the EKF (SPEC §4.C) and the high-innovation inlier rescue (§4.E).
//
// §4.C: each hypothesis x̂_i is the EKF mean update of the prior with 3 ICMs drawn at random;
// every ICM is predicted under x̂_i, and its support is the ICMs with |z − h(x̂_i)| < τ. The
// most supported hypothesis wins (tie: the lower Σ|z − h|² over its support); after each
// improvement n_hyp = log(1 − μ) / log(1 − ε³), ε = support / |ICM|, capped at
// max_hypotheses. Its support is the set of low-innovation inliers (LII).
// With fewer than 3 ICMs there is no RANSAC: the LII set is empty and every ICM goes to the
// high-innovation test (i.e. is gated against the prior prediction, since partial update 1
// then has nothing to do).
//
// §4.E: after partial update 1 with the LIIs, every other ICM is re-predicted from the updated
// x, P and kept as a high-innovation inlier (HII) if νᵀ S⁻¹ ν < χ²₂(hii_gate_probability).

#include <cstddef>
#include <span>
#include <vector>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/filter/ekf_update.hpp"
#include "ekfslam/filter/individual_compatibility.hpp"

namespace ekfslam::filter {

struct FilterRansacConfig {
  double inlier_threshold_px = 2.0;    ///< τ: support if |z − h(x̂_i)| < τ
  double confidence = 0.99;            ///< μ of the adaptive hypothesis count
  std::size_t max_hypotheses = 1000;   ///< start and cap of n_hyp
  double hii_gate_probability = 0.99;  ///< χ²₂ quantile of the HII gate (9.21; Civera: 0.95)
};

struct FilterRansacResult {
  /// Indices into the ICM list, increasing: the support of the winning hypothesis.
  std::vector<std::size_t> low_innovation_inliers;
  std::size_t hypotheses = 0;         ///< hypotheses drawn (failed ones included)
  std::size_t failed_hypotheses = 0;  ///< whose mean update failed (skipped)
};

/// SPEC §4.C on the ICMs of the prior `state`. Draws 3·hypotheses indices from `rng`. Throws
/// std::invalid_argument when confidence is not in (0, 1), inlier_threshold_px ≤ 0 or an ICM's
/// feature is out of range (a caller bug).
FilterRansacResult find_low_innovation_inliers(const EkfState& state,
                                               std::span<const IndividuallyCompatibleMatch> matches,
                                               const camera::PinholeCamera& camera,
                                               const FilterRansacConfig& config,
                                               const UpdateConfig& update_config,
                                               core::RandomSource& rng);

/// SPEC §4.E on the state after partial update 1: the indices (into `matches`, increasing) of
/// the ICMs not in `low_innovation_inliers` that pass the HII gate at the updated x, P. Throws
/// std::invalid_argument for an LII index ≥ matches.size() or a gate probability not in (0, 1).
std::vector<std::size_t> find_high_innovation_inliers(
    const EkfState& updated_state, std::span<const IndividuallyCompatibleMatch> matches,
    std::span<const std::size_t> low_innovation_inliers, const camera::PinholeCamera& camera,
    const FilterRansacConfig& config, const UpdateConfig& update_config);

/// The observations {feature, pixel} of matches[indices[j]], written to `out` (cleared first;
/// reuse it across steps), for filter::update(). Throws std::invalid_argument for an index
/// ≥ matches.size().
void to_observations(std::span<const IndividuallyCompatibleMatch> matches,
                     std::span<const std::size_t> indices, std::vector<Observation>& out);

}  // namespace ekfslam::filter
