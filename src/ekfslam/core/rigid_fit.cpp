#include "ekfslam/core/rigid_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

namespace ekfslam::core {
namespace {

// Relative size below which the second principal axis of a point set counts as absent.
constexpr double kCollinearTolerance = 1e-10;
// Absolute spread [m²] below which a point set counts as a single point.
constexpr double kCoincidentTolerance = 1e-18;

bool spans_a_plane(const Mat3& scatter) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter, Eigen::EigenvaluesOnly);
  const Vec3 lambda = eig.eigenvalues();  // ascending
  return lambda[2] > kCoincidentTolerance && lambda[1] > kCollinearTolerance * lambda[2];
}

}  // namespace

std::optional<Pose> fit_rigid_transform(std::span<const Vec3> src, std::span<const Vec3> dst,
                                        std::span<const double> weights) {
  const std::size_t n = src.size();
  if (dst.size() != n || (!weights.empty() && weights.size() != n)) {
    return std::nullopt;
  }
  auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };

  double w_sum = 0.0;
  std::size_t n_positive = 0;
  Vec3 c_src = Vec3::Zero();
  Vec3 c_dst = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weight(i);
    if (!std::isfinite(w) || w < 0.0 || !src[i].allFinite() || !dst[i].allFinite()) {
      return std::nullopt;
    }
    if (w > 0.0) {
      ++n_positive;
    }
    w_sum += w;
    c_src += w * src[i];
    c_dst += w * dst[i];
  }
  if (n_positive < 3 || w_sum <= 0.0) {
    return std::nullopt;
  }
  c_src /= w_sum;
  c_dst /= w_sum;

  Mat3 H = Mat3::Zero();  // cross-covariance Σ w (s − c_s)(d − c_d)ᵀ
  Mat3 S_src = Mat3::Zero();
  Mat3 S_dst = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weight(i);
    const Vec3 a = src[i] - c_src;
    const Vec3 b = dst[i] - c_dst;
    H += w * a * b.transpose();
    S_src += w * a * a.transpose();
    S_dst += w * b * b.transpose();
  }
  if (!spans_a_plane(S_src / w_sum) || !spans_a_plane(S_dst / w_sum)) {
    return std::nullopt;
  }

  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3& U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  Mat3 D = Mat3::Identity();
  D(2, 2) = (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0;  // no reflections
  const Mat3 R = V * D * U.transpose();

  Pose T;
  T.q = quat_from_rotation_matrix(R);
  T.t = c_dst - rotate(T.q, c_src);
  return T;
}

}  // namespace ekfslam::core
