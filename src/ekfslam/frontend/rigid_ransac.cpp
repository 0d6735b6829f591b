#include "ekfslam/frontend/rigid_ransac.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ekfslam/core/rigid_fit.hpp"

namespace ekfslam::frontend {
namespace {

// Bound on the refit → re-classify rounds after the sampling loop (SPEC §2.4: "then a
// least-squares refit on all inliers"); the set settles in one or two rounds in practice.
constexpr int kMaxRefits = 3;

// Hypotheses needed so that, with inlier ratio `inlier_ratio`, an all-inlier 3-point sample
// is drawn with probability `confidence`: N = log(1 − p) / log(1 − ε³).
double required_iterations(double inlier_ratio, double confidence) {
  const double p_good = inlier_ratio * inlier_ratio * inlier_ratio;
  if (p_good >= 1.0) {
    return 0.0;  // every sample is all-inlier: the current one is enough
  }
  if (p_good <= 0.0 || confidence >= 1.0) {
    return std::numeric_limits<double>::infinity();
  }
  if (confidence <= 0.0) {
    return 0.0;
  }
  return std::log(1.0 - confidence) / std::log1p(-p_good);
}

// Three distinct indices, uniform over [0, n)³ without repetition (n ≥ 3).
std::array<std::size_t, 3> draw_three_distinct(std::size_t n, core::RandomSource& rng) {
  const std::size_t i0 = rng.uniform_index(n);
  std::size_t i1 = rng.uniform_index(n - 1);
  if (i1 >= i0) {
    ++i1;
  }
  std::size_t i2 = rng.uniform_index(n - 2);
  const std::size_t lo = std::min(i0, i1);
  const std::size_t hi = std::max(i0, i1);
  if (i2 >= lo) {
    ++i2;
  }
  if (i2 >= hi) {
    ++i2;
  }
  return {i0, i1, i2};
}

struct Support {
  std::size_t count = 0;
  double residual_sum = 0.0;  ///< Σ |dst − T(src)|² over the inliers [m²]

  bool better_than(const Support& other) const {
    return count > other.count || (count == other.count && residual_sum < other.residual_sum);
  }
};

// Counts the pairs with |dst − T(src)|² < threshold_sq[i]; no allocation.
Support score(const core::Pose& T, std::span<const Vec3> src, std::span<const Vec3> dst,
              std::span<const double> threshold_sq) {
  const Mat3 R = T.rotation();
  Support s;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const double r2 = (dst[i] - (R * src[i] + T.t)).squaredNorm();
    if (r2 < threshold_sq[i]) {
      ++s.count;
      s.residual_sum += r2;
    }
  }
  return s;
}

// The inlier indices of T (into `inliers`, cleared first) and the matching 0/1 weights.
void classify(const core::Pose& T, std::span<const Vec3> src, std::span<const Vec3> dst,
              std::span<const double> threshold_sq, std::vector<std::size_t>& inliers,
              std::vector<double>& weights) {
  const Mat3 R = T.rotation();
  inliers.clear();
  for (std::size_t i = 0; i < src.size(); ++i) {
    const bool in = (dst[i] - (R * src[i] + T.t)).squaredNorm() < threshold_sq[i];
    weights[i] = in ? 1.0 : 0.0;
    if (in) {
      inliers.push_back(i);
    }
  }
}

double inlier_rms(const core::Pose& T, std::span<const Vec3> src, std::span<const Vec3> dst,
                  std::span<const std::size_t> inliers) {
  if (inliers.empty()) {
    return 0.0;
  }
  const Mat3 R = T.rotation();
  double sum = 0.0;
  for (const std::size_t i : inliers) {
    sum += (dst[i] - (R * src[i] + T.t)).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(inliers.size()));
}

}  // namespace

RansacResult ransac_rigid_transform(std::span<const Vec3> src, std::span<const Vec3> dst,
                                    const RansacConfig& config, core::RandomSource& rng) {
  if (src.size() != dst.size()) {
    throw std::invalid_argument("ransac_rigid_transform: src and dst differ in size");
  }
  const std::size_t n = src.size();
  RansacResult result;
  if (n < 3 || n < config.min_inliers) {
    result.status = RansacStatus::too_few_correspondences;
    return result;
  }

  // Per-pair squared threshold: (base + ratio · z_dst)², z_dst clamped at 0 (points behind
  // the camera get the base threshold). Computed once, outside the sampling loop.
  std::vector<double> threshold_sq(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double thr = config.inlier_base_m + config.inlier_depth_ratio * std::max(0.0, dst[i].z());
    threshold_sq[i] = thr * thr;
  }

  // SPEC §2.4: 3-point hypotheses, keep the best support, adaptive iteration count.
  std::array<Vec3, 3> sample_src;
  std::array<Vec3, 3> sample_dst;
  core::Pose best_T;
  Support best;
  bool any_fit = false;
  double needed = std::numeric_limits<double>::infinity();
  std::size_t iterations = 0;
  while (iterations < config.max_iterations && static_cast<double>(iterations) < needed) {
    ++iterations;
    const std::array<std::size_t, 3> idx = draw_three_distinct(n, rng);
    for (std::size_t k = 0; k < 3; ++k) {
      sample_src[k] = src[idx[k]];
      sample_dst[k] = dst[idx[k]];
    }
    const std::optional<core::Pose> T = core::fit_rigid_transform(sample_src, sample_dst);
    if (!T) {
      continue;  // degenerate sample (collinear / coincident / non-finite)
    }
    const Support s = score(*T, src, dst, threshold_sq);
    if (!any_fit || s.better_than(best)) {
      any_fit = true;
      best = s;
      best_T = *T;
      needed = required_iterations(static_cast<double>(s.count) / static_cast<double>(n),
                                   config.confidence);
    }
  }
  result.iterations = iterations;
  if (!any_fit) {
    result.status = RansacStatus::degenerate;
    return result;
  }

  std::vector<double> weights(n, 0.0);
  classify(best_T, src, dst, threshold_sq, result.inliers, weights);
  result.T_dst_src = best_T;
  if (result.inliers.size() < config.min_inliers) {
    result.status = RansacStatus::too_few_inliers;
    result.inlier_rms_m = inlier_rms(best_T, src, dst, result.inliers);
    return result;
  }

  // Least-squares refit on all inliers; re-classify with the refit and refit again while the
  // set changes (bounded). The reported pose is always the refit of the reported inliers.
  if (const std::optional<core::Pose> T = core::fit_rigid_transform(src, dst, weights)) {
    result.T_dst_src = *T;
    std::vector<std::size_t> candidate;
    candidate.reserve(n);
    std::vector<double> candidate_weights(n, 0.0);
    for (int round = 1; round < kMaxRefits; ++round) {
      classify(result.T_dst_src, src, dst, threshold_sq, candidate, candidate_weights);
      if (candidate == result.inliers || candidate.size() < config.min_inliers) {
        break;
      }
      const std::optional<core::Pose> T_next =
          core::fit_rigid_transform(src, dst, candidate_weights);
      if (!T_next) {
        break;
      }
      result.T_dst_src = *T_next;
      result.inliers.swap(candidate);
    }
  }
  // (If the first refit is degenerate — inliers collinear in one set, which a 3-point sample
  // that fitted makes all but impossible — the best hypothesis is kept.)
  result.inlier_rms_m = inlier_rms(result.T_dst_src, src, dst, result.inliers);
  result.status = RansacStatus::ok;
  return result;
}

}  // namespace ekfslam::frontend
