#include "ekfslam/frontend/rigid_ransac.hpp"

#include <stdexcept>

#include "ekfslam/core/rigid_fit.hpp"
#include "ekfslam/frontend/anisotropic_fit.hpp"

namespace ekfslam::frontend {

std::optional<Mat7> bootstrap_covariance(std::span<const Vec3> src, std::span<const Vec3> dst,
                                         const core::Pose& estimate, const BootstrapConfig& config,
                                         core::RandomSource& rng, std::span<const Mat3> src_cov,
                                         std::span<const Mat3> dst_cov) {
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  const std::size_t n = src.size();
  const bool weighted = !src_cov.empty() || !dst_cov.empty();
  if (dst.size() != n || (weighted && (src_cov.size() != n || dst_cov.size() != n))) {
    throw std::invalid_argument("bootstrap_covariance: src, dst and covariances differ in size");
  }
  if (n < 3 || config.resamples < 2) {
    return std::nullopt;
  }

  // SPEC §2.6: resample the pairs with replacement, refit, collect [Δr, Δq]. Buffers reused.
  std::vector<Vec3> resampled_src(n);
  std::vector<Vec3> resampled_dst(n);
  std::vector<Mat3> resampled_src_cov(weighted ? n : 0);
  std::vector<Mat3> resampled_dst_cov(weighted ? n : 0);
  std::vector<Vec7> samples;
  samples.reserve(config.resamples);
  for (std::size_t b = 0; b < config.resamples; ++b) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = rng.uniform_index(n);
      resampled_src[i] = src[j];
      resampled_dst[i] = dst[j];
      if (weighted) {
        resampled_src_cov[i] = src_cov[j];
        resampled_dst_cov[i] = dst_cov[j];
      }
    }
    std::optional<core::Pose> T = core::fit_rigid_transform(resampled_src, resampled_dst);
    if (T && weighted) {
      T = refine_rigid_transform(resampled_src, resampled_dst, resampled_src_cov, resampled_dst_cov,
                                 *T);
    }
    if (!T) {
      continue;  // degenerate resample (e.g. too few distinct pairs drawn)
    }
    // q and −q are the same rotation: keep every sample in the estimate's hemisphere so the
    // sample covariance measures the spread of the rotation, not the sign ambiguity.
    const Quat q = T->q.dot(estimate.q) < 0.0 ? Quat(-T->q) : T->q;
    Vec7 x;
    x << T->t, q;
    samples.push_back(x);
  }
  const std::size_t m = samples.size();
  if (m < 2 || 2 * m < config.resamples) {
    return std::nullopt;
  }

  Vec7 mean = Vec7::Zero();
  for (const Vec7& x : samples) {
    mean += x;
  }
  mean /= static_cast<double>(m);
  Mat7 cov = Mat7::Zero();
  for (const Vec7& x : samples) {
    const Vec7 d = x - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= static_cast<double>(m - 1);
  cov = 0.5 * (cov + cov.transpose()).eval();

  // Diagonal floor (floor² added) so Q is never singular — the Δq block alone has rank 3.
  const double tf2 = config.translation_floor_m * config.translation_floor_m;
  const double rf2 = config.rotation_floor * config.rotation_floor;
  for (int k = 0; k < 3; ++k) {
    cov(k, k) += tf2;
  }
  for (int k = 3; k < 7; ++k) {
    cov(k, k) += rf2;
  }
  return cov;
}

}  // namespace ekfslam::frontend
