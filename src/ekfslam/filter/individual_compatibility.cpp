#include "ekfslam/filter/individual_compatibility.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ekfslam/core/chi_square.hpp"

namespace ekfslam::filter {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

void check_inputs(const EkfState& state, const frontend::Descriptors& map_descriptors,
                  const frontend::FrameFeatures& frame) {
  if (map_descriptors.size() != state.feature_count()) {
    throw std::invalid_argument(
        "find_individually_compatible_matches: " + std::to_string(map_descriptors.size()) +
        " map descriptors for " + std::to_string(state.feature_count()) + " features");
  }
  if (frame.descriptors.size() != frame.keypoints.size()) {
    throw std::invalid_argument(
        "find_individually_compatible_matches: " + std::to_string(frame.descriptors.size()) +
        " descriptors for " + std::to_string(frame.keypoints.size()) + " keypoints");
  }
  if (!map_descriptors.empty() && !frame.descriptors.empty() &&
      (map_descriptors.kind() != frame.descriptors.kind() ||
       map_descriptors.dimension() != frame.descriptors.dimension())) {
    throw std::invalid_argument(
        "find_individually_compatible_matches: map and frame descriptors differ in kind or "
        "dimension");
  }
}

/// The L2 distance of two float rows if it is below `bound`, +∞ otherwise (stops summing
/// once the partial sum reaches bound²).
double l2_distance_below(const float* a, const float* b, std::size_t dimension, double bound) {
  const double bound_sq = bound * bound;
  double sum = 0.0;
  constexpr std::size_t kChunk = 16;
  std::size_t k = 0;
  while (k < dimension) {
    const std::size_t end = k + kChunk < dimension ? k + kChunk : dimension;
    for (; k < end; ++k) {
      const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
      sum += d * d;
    }
    if (sum >= bound_sq) {
      return kInfinity;
    }
  }
  return std::sqrt(sum);
}

/// The best keypoint of one feature inside its ellipse.
struct Candidate {
  std::size_t keypoint = kNone;
  double distance = kInfinity;
  double nis = 0.0;
};

Candidate best_in_ellipse(std::size_t feature, const PredictedObservation& prediction,
                          const Eigen::LLT<Mat2>& S_llt, double gate,
                          const frontend::Descriptors& map_descriptors,
                          const frontend::FrameFeatures& frame, double max_distance) {
  const Vec2& h = prediction.pixel;
  // The ellipse dᵀ S⁻¹ d < g lies inside |d_u| < √(g S_uu), |d_v| < √(g S_vv).
  const double half_u = std::sqrt(gate * prediction.S(0, 0));
  const double half_v = std::sqrt(gate * prediction.S(1, 1));
  const bool l2 = map_descriptors.kind() == frontend::DescriptorKind::float_l2;
  const std::size_t dimension = map_descriptors.dimension();
  Candidate best;
  for (std::size_t k = 0; k < frame.keypoints.size(); ++k) {
    const Vec2 d = frame.keypoints[k].pixel - h;
    if (std::abs(d.x()) >= half_u || std::abs(d.y()) >= half_v) {
      continue;
    }
    const double nis = S_llt.matrixL().solve(d).squaredNorm();  // dᵀ S⁻¹ d = |L⁻¹ d|²
    if (!(nis < gate)) {
      continue;
    }
    const double bound = best.distance < max_distance ? best.distance : max_distance;
    const double distance = l2 ? l2_distance_below(map_descriptors.float_row(feature),
                                                   frame.descriptors.float_row(k), dimension, bound)
                               : map_descriptors.distance(feature, frame.descriptors, k);
    if (distance < bound) {
      best = Candidate{k, distance, nis};
    }
  }
  return best;
}

}  // namespace

IndividualCompatibilityResult find_individually_compatible_matches(
    const EkfState& state, const frontend::Descriptors& map_descriptors,
    const frontend::FrameFeatures& frame, const camera::PinholeCamera& camera,
    const IndividualCompatibilityConfig& config, const UpdateConfig& update_config) {
  check_inputs(state, map_descriptors, frame);
  const double gate = core::chi_square_quantile(config.gate_probability, 2.0);
  const double max_distance = map_descriptors.kind() == frontend::DescriptorKind::float_l2
                                  ? config.max_descriptor_distance_l2
                                  : config.max_descriptor_distance_hamming;

  const std::size_t m = state.feature_count();
  IndividualCompatibilityResult result;
  result.predicted_visible.reserve(m);
  std::vector<IndividuallyCompatibleMatch> candidates;
  candidates.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::optional<PredictedObservation> prediction =
        predict_observation(state, i, camera, update_config);
    if (!prediction || !camera.in_image(prediction->pixel, config.image_margin_px)) {
      continue;
    }
    result.predicted_visible.push_back(PredictedFeature{i, *prediction});
    const Eigen::LLT<Mat2> S_llt(prediction->S);
    if (S_llt.info() != Eigen::Success || !prediction->S.allFinite()) {
      continue;  // no search region; visible all the same
    }
    const Candidate best =
        best_in_ellipse(i, *prediction, S_llt, gate, map_descriptors, frame, max_distance);
    if (best.keypoint == kNone) {
      continue;
    }
    candidates.push_back(IndividuallyCompatibleMatch{i, best.keypoint,
                                                     frame.keypoints[best.keypoint].pixel,
                                                     *prediction, best.nis, best.distance});
  }

  // One owner per keypoint: the smaller descriptor distance, ties to the lower feature index
  // (candidates come in increasing feature order, so the first claim keeps a tie).
  std::vector<std::size_t> owner(frame.keypoints.size(), kNone);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::size_t& o = owner[candidates[c].keypoint];
    if (o == kNone || candidates[c].descriptor_distance < candidates[o].descriptor_distance) {
      o = c;
    }
  }
  result.matches.reserve(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (owner[candidates[c].keypoint] == c) {
      result.matches.push_back(candidates[c]);
    }
  }
  result.lost_contested = candidates.size() - result.matches.size();
  return result;
}

}  // namespace ekfslam::filter
