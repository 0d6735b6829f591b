#include "ekfslam/frontend/anisotropic_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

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
  core::Pose T = T_init;
  Mat6 H;
  Vec6 g;
  std::optional<double> cost = evaluate(T, &H, &g);
  if (!cost) {
    return std::nullopt;
  }
  if (const Eigen::LDLT<Mat6> normal(H);
      normal.info() != Eigen::Success || !(normal.vectorD().array() > 0.0).all()) {
    return std::nullopt;  // singular normal equations: the pairs do not determine T
  }
  // Levenberg–Marquardt: a step is taken only when it lowers the cost, so the result is
  // never worse than T_init (plain Gauss–Newton wandered metres along a nearly unobservable
  // direction of nearly collinear points, docs/method.md).
  double lambda = config.initial_damping;
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    bool accepted = false;
    Vec6 delta = Vec6::Zero();
    while (!accepted && lambda <= config.max_damping) {
      Mat6 damped = H;
      damped.diagonal() += lambda * H.diagonal();
      delta = Eigen::LDLT<Mat6>(damped).solve(g);
      if (!delta.allFinite()) {
        return std::nullopt;
      }
      const core::Pose candidate = step(T, delta);
      const std::optional<double> candidate_cost = evaluate(candidate, nullptr, nullptr);
      if (candidate_cost && *candidate_cost <= *cost) {
        T = candidate;
        accepted = true;
        lambda = std::max(lambda * 0.1, config.initial_damping * 1e-3);
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || delta.norm() < config.tolerance) {
      break;  // no step lowers the cost any more, or converged
    }
    cost = evaluate(T, &H, &g);
    if (!cost) {
      return std::nullopt;
    }
  }
  return T;
}

}  // namespace ekfslam::frontend
