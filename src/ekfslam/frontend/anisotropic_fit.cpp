#include "ekfslam/frontend/anisotropic_fit.hpp"

#include <Eigen/Cholesky>

#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::frontend {
namespace {

using Mat36 = Eigen::Matrix<double, 3, 6>;

}  // namespace

std::optional<core::Pose> refine_rigid_transform(
    std::span<const Vec3> src, std::span<const Vec3> dst, std::span<const Mat3> src_cov,
    std::span<const Mat3> dst_cov, const core::Pose& T_init, const AnisotropicFitConfig& config) {
  const std::size_t n = src.size();
  if (n < 3 || dst.size() != n || src_cov.size() != n || dst_cov.size() != n) {
    return std::nullopt;
  }
  core::Pose T = T_init;
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    const Mat3 R = T.rotation();
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 y = R * src[i] + T.t;
      const Vec3 r = dst[i] - y;
      const Eigen::LLT<Mat3> C(dst_cov[i] + R * src_cov[i] * R.transpose());
      if (C.info() != Eigen::Success) {
        return std::nullopt;
      }
      // d(predicted dst)/dδ at δ = 0 for Exp(δ) T: [−[y]×, I].
      Mat36 J;
      J.leftCols<3>() = -core::skew(y);
      J.rightCols<3>().setIdentity();
      const Mat36 WJ = C.solve(J);  // W J with W = C⁻¹
      H.noalias() += J.transpose() * WJ;
      g.noalias() += WJ.transpose() * r;
    }
    const Eigen::LDLT<Mat6> normal(H);
    if (normal.info() != Eigen::Success || !(normal.vectorD().array() > 0.0).all()) {
      return std::nullopt;
    }
    const Vec6 delta = normal.solve(g);
    if (!delta.allFinite()) {
      return std::nullopt;
    }
    const Quat dq = core::quat_from_rotation_vector(delta.head<3>());
    T.q = core::quat_normalize(core::quat_multiply(dq, T.q));
    T.t = core::rotate(dq, T.t) + delta.tail<3>();
    if (delta.norm() < config.tolerance) {
      break;
    }
  }
  return T;
}

}  // namespace ekfslam::frontend
