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
  // The cost at T and, when H and g are given, its Gauss–Newton normal equations there.
  const auto evaluate = [&](const core::Pose& T, Mat6* H, Vec6* g) -> std::optional<double> {
    const Mat3 R = T.rotation();
    double cost = 0.0;
    if (H != nullptr) {
      H->setZero();
      g->setZero();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 y = R * src[i] + T.t;
      const Vec3 r = dst[i] - y;
      const Eigen::LLT<Mat3> C(dst_cov[i] + R * src_cov[i] * R.transpose());
      if (C.info() != Eigen::Success) {
        return std::nullopt;
      }
      cost += r.dot(C.solve(r));
      if (H != nullptr) {
        // d(predicted dst)/dδ at δ = 0 for Exp(δ) T: [−[y]×, I].
        Mat36 J;
        J.leftCols<3>() = -core::skew(y);
        J.rightCols<3>().setIdentity();
        const Mat36 WJ = C.solve(J);  // W J with W = C⁻¹
        H->noalias() += J.transpose() * WJ;
        g->noalias() += WJ.transpose() * r;
      }
    }
    return cost;
  };
  const auto step = [](const core::Pose& T, const Vec6& delta) {
    const Quat dq = core::quat_from_rotation_vector(delta.head<3>());
    return core::Pose{core::rotate(dq, T.t) + delta.tail<3>(),
                      core::quat_normalize(core::quat_multiply(dq, T.q))};
  };
  // Gauss–Newton. Its weights follow R, which its steps do not differentiate, so a step can
  // raise the cost, and on nearly collinear points it can wander metres along a nearly
  // unobservable direction (docs/method.md): when it ends above T_init's cost, T_init is
  // kept, so the result is never worse than the start. (Levenberg–Marquardt on the same cost
  // was measured 30–45 % slower in VRO: the moving weights spoil many of its steps.)
  core::Pose T = T_init;
  std::optional<double> start_cost;
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    Mat6 H;
    Vec6 g;
    const std::optional<double> cost = evaluate(T, &H, &g);
    if (!cost) {
      return std::nullopt;
    }
    if (iteration == 0) {
      start_cost = cost;
    }
    const Eigen::LDLT<Mat6> normal(H);
    if (normal.info() != Eigen::Success || !(normal.vectorD().array() > 0.0).all()) {
      return std::nullopt;  // singular normal equations: the pairs do not determine T
    }
    const Vec6 delta = normal.solve(g);
    if (!delta.allFinite()) {
      return std::nullopt;
    }
    T = step(T, delta);
    if (delta.norm() < config.tolerance) {
      break;
    }
  }
  const std::optional<double> end_cost = evaluate(T, nullptr, nullptr);
  if (start_cost && (!end_cost || *end_cost > *start_cost)) {
    return T_init;
  }
  return T;
}

}  // namespace ekfslam::frontend
