#include "ekfslam/loop/process_link.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "ekfslam/core/error.hpp"
#include "ekfslam/core/pose_error.hpp"
#include "ekfslam/core/quaternion.hpp"

namespace ekfslam::loop {
namespace {

void add_floor(Mat6& C, double floor_sigma_t, double floor_sigma_r) {
  C.diagonal().head<3>().array() += floor_sigma_t * floor_sigma_t;
  C.diagonal().tail<3>().array() += floor_sigma_r * floor_sigma_r;
}

/// The Jacobians of T_a_c = T_a_b ∘ T_b_c over the minimal coordinates, with respect to
/// T_a_b (`J_ab`) and T_b_c (`J_bc`).
void compound_jacobians(const core::Pose& T_a_b, const core::Pose& T_b_c, Mat6& J_ab, Mat6& J_bc) {
  const Mat3 R_ab = T_a_b.rotation();
  J_ab = Mat6::Identity();
  J_ab.topRightCorner<3, 3>() = -R_ab * core::skew(T_b_c.t);
  J_ab.bottomRightCorner<3, 3>() = T_b_c.rotation().transpose();
  J_bc = Mat6::Identity();
  J_bc.topLeftCorner<3, 3>() = R_ab;
}

}  // namespace

Mat6 relative_pose_covariance(const core::Pose& T_world_anchor, const core::Pose& T_world_cam,
                              const Mat7& P_pose) {
  Mat6 A = Mat6::Identity();
  A.topLeftCorner<3, 3>() = T_world_anchor.rotation().transpose();
  const Mat6 C = A * core::minimal_pose_covariance(T_world_cam.q, P_pose) * A.transpose();
  return 0.5 * (C + C.transpose());
}

RelativePose make_link(const pipeline::FilterProcess& ended, const core::Pose& T_world_next_anchor,
                       double floor_sigma_t, double floor_sigma_r, const Mat6& fallback) {
  RelativePose link;
  link.T_a_b = core::compose(core::inverse(ended.T_world_anchor), T_world_next_anchor);
  Mat6 C = relative_pose_covariance(ended.T_world_anchor, ended.T_world_cam, ended.pose_covariance);
  add_floor(C, floor_sigma_t, floor_sigma_r);
  link.covariance = usable_covariance(C, fallback);
  return link;
}

Mat6 usable_covariance(const Mat6& C, const Mat6& fallback) {
  const bool usable = C.allFinite() && Eigen::LLT<Mat6>(C).info() == Eigen::Success;
  return usable ? C : fallback;
}

Mat6 compound_covariance(const core::Pose& T_a_b, const Mat6& C_ab, const core::Pose& T_b_c,
                         const Mat6& C_bc) {
  Mat6 J_ab, J_bc;
  compound_jacobians(T_a_b, T_b_c, J_ab, J_bc);
  const Mat6 C = J_ab * C_ab * J_ab.transpose() + J_bc * C_bc * J_bc.transpose();
  return 0.5 * (C + C.transpose());
}

Mat6 covariance_between(const core::Pose& T_a_i, const Mat6& C_ai, const core::Pose& T_a_j,
                        const Mat6& C_aj, double floor_sigma_t, double floor_sigma_r) {
  const core::Pose T_i_j = core::compose(core::inverse(T_a_i), T_a_j);
  Mat6 J_ai, J_ij;
  compound_jacobians(T_a_i, T_i_j, J_ai, J_ij);
  // J_ij = diag(R_ai, I): its inverse is diag(R_aiᵀ, I).
  Mat6 J_ij_inv = Mat6::Identity();
  J_ij_inv.topLeftCorner<3, 3>() = T_a_i.rotation().transpose();
  Mat6 D = J_ij_inv * (C_aj - J_ai * C_ai * J_ai.transpose()) * J_ij_inv.transpose();
  D = 0.5 * (D + D.transpose());
  if (!D.allFinite()) {
    return Mat6::Identity();  // a broken covariance (SPEC §8): 1 m², 1 rad², as make_link
  }
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(D);
  Mat6 C = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() *
           eigen.eigenvectors().transpose();
  add_floor(C, floor_sigma_t, floor_sigma_r);
  return 0.5 * (C + C.transpose());
}

Mat6 inverse_covariance(const core::Pose& T_a_b, const Mat6& C_ab) {
  // T_b_a = (−Rᵀ t, q*); with T_a_b ⊕ δ = (t + δt, q ⊗ exp(δθ)):
  //   δt_ba = −Rᵀ δt + [t_ba]× δθ,   δθ_ba = −R δθ.
  const Mat3 R = T_a_b.rotation();
  const Vec3 t_ba = -R.transpose() * T_a_b.t;
  Mat6 J = Mat6::Zero();
  J.topLeftCorner<3, 3>() = -R.transpose();
  J.topRightCorner<3, 3>() = core::skew(t_ba);
  J.bottomRightCorner<3, 3>() = -R;
  const Mat6 C = J * C_ab * J.transpose();
  return 0.5 * (C + C.transpose());
}

RelativePose compose(const RelativePose& a_b, const RelativePose& b_c) {
  return {core::compose(a_b.T_a_b, b_c.T_a_b),
          compound_covariance(a_b.T_a_b, a_b.covariance, b_c.T_a_b, b_c.covariance)};
}

RelativePose invert(const RelativePose& a_b) {
  return {core::inverse(a_b.T_a_b), inverse_covariance(a_b.T_a_b, a_b.covariance)};
}

void fuse_measurements(core::Pose& T_a, Mat6& information_a, const core::Pose& T_b,
                       const Mat6& information_b) {
  const Mat6 information =
      0.5 * (information_a + information_b + (information_a + information_b).transpose());
  const Eigen::LLT<Mat6> llt(information);
  if (!information.allFinite() || llt.info() != Eigen::Success) {
    throw InputError("fuse_measurements: the information is not positive definite");
  }
  const Vec6 delta = core::minimal_pose_error(T_a, T_b);
  const Vec6 step = llt.solve(information_b * delta);
  T_a = {T_a.t + step.head<3>(), core::quat_normalize(core::quat_multiply(
                                     T_a.q, core::quat_from_rotation_vector(step.tail<3>())))};
  information_a = information;
}

}  // namespace ekfslam::loop
