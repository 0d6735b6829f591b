#pragma once
// Shared scenes for the filter tests: an SR4000-like camera, random poses, random
// positive-definite covariances and random states whose features lie in view; the pose NEES
// of the Monte-Carlo consistency tests (eval/pose_nees.hpp).

#include <Eigen/Cholesky>
#include <cstddef>

#include "ekfslam/camera/pinhole_camera.hpp"
#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/core/random.hpp"
#include "ekfslam/eval/pose_nees.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter::test {

/// 176×144 px, ~43.6°×34.6° field of view, with or without distortion.
inline camera::PinholeCamera sr4000_camera(bool distorted = true) {
  camera::CameraIntrinsics in;
  in.width = 176;
  in.height = 144;
  in.fx = 220.0;
  in.fy = 225.0;
  in.cx = 88.3;
  in.cy = 71.2;
  if (distorted) {
    in.k1 = -0.28;
    in.k2 = 0.07;
    in.p1 = 1e-3;
    in.p2 = -5e-4;
  }
  return camera::PinholeCamera(in);
}

inline Quat random_unit_quat(core::RandomSource& rng) {
  return Quat(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
}

inline core::Pose random_pose(core::RandomSource& rng) {
  return core::Pose{rng.normal_vec3(2.0), random_unit_quat(rng)};
}

/// A camera-frame point well inside the field of view, 1–6 m away.
inline Vec3 random_point_in_view(core::RandomSource& rng) {
  const double z = rng.uniform(1.0, 6.0);
  return {rng.uniform(-0.3, 0.3) * z, rng.uniform(-0.25, 0.25) * z, z};
}

/// A dense, correlated, positive-definite n×n covariance: pose entries ~(5 cm)², (0.01)²,
/// feature entries ~(10 cm)².
inline MatX random_covariance(core::RandomSource& rng, Eigen::Index n) {
  MatX A(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const double scale = r < 3 ? 0.05 : (r < 7 ? 0.01 : 0.1);
    for (Eigen::Index c = 0; c < n; ++c) {
      A(r, c) = scale * rng.normal();
    }
  }
  MatX P = A * A.transpose() / static_cast<double>(n);
  P.diagonal().array() += 1e-6;
  return (0.5 * (P + P.transpose())).eval();  // exactly symmetric
}

/// A state with m features in view of a random camera pose and a random dense P.
inline EkfState random_state(core::RandomSource& rng, std::size_t m) {
  const core::Pose T_world_cam = random_pose(rng);
  EkfState state;
  state.x.resize(feature_offset(m));
  state.x.head<kPoseSize>() = to_vector(T_world_cam);
  for (std::size_t i = 0; i < m; ++i) {
    state.x.segment<3>(feature_offset(i)) = T_world_cam.transform(random_point_in_view(rng));
    FeatureInfo info;
    info.id = state.next_feature_id++;
    info.descriptor_ref = 100 + i;
    state.features.push_back(info);
  }
  state.P = random_covariance(rng, state.dimension());
  return state;
}

/// A robocentric state: random_state() with an origin block (a random pose) after the
/// features and a random dense P over all of it.
inline EkfState random_robocentric_state(core::RandomSource& rng, std::size_t m) {
  EkfState state = random_state(rng, m);
  const Eigen::Index n = state.dimension();
  state.x.conservativeResize(n + kOriginSize);
  state.x.tail<kOriginSize>() = to_vector(random_pose(rng));
  state.has_origin = true;
  state.P = random_covariance(rng, n + kOriginSize);
  return state;
}

/// The full-state Jacobian that is the identity except for a 4×4 block on q.
inline MatX identity_except_quat(Eigen::Index n, const Mat4& J_q) {
  MatX J = MatX::Identity(n, n);
  J.block<4, 4>(kQuatOffset, kQuatOffset) = J_q;
  return J;
}

/// The textbook EKF update with dense matrices — S = H P Hᵀ + R, K = P Hᵀ S⁻¹, x + K ν,
/// P in Joseph form, symmetrized — then q/|q| with J P Jᵀ: the reference the block-wise
/// updates are tested against.
inline EkfState textbook_update(const EkfState& prior, const MatX& H, const VecX& nu,
                                const MatX& R) {
  const Eigen::Index n = prior.dimension();
  const MatX S = H * prior.P * H.transpose() + R;
  const MatX K = S.ldlt().solve(H * prior.P).transpose();
  EkfState post = prior;
  post.x = prior.x + K * nu;
  const MatX I_KH = MatX::Identity(n, n) - K * H;
  MatX P = I_KH * prior.P * I_KH.transpose() + K * R * K.transpose();
  P = (0.5 * (P + P.transpose())).eval();
  const Quat q = post.x.segment<4>(kQuatOffset);
  const Mat4 J_q = (Mat4::Identity() - q.normalized() * q.normalized().transpose()) / q.norm();
  const MatX J = identity_except_quat(n, J_q);
  post.x.segment<4>(kQuatOffset) = q.normalized();
  post.P = J * P * J.transpose();
  return post;
}

/// ∂q/∂δθ at δθ = 0 for q = q̂ ⊗ exp(δθ): ½ L(q̂) [0; I].
inline Eigen::Matrix<double, 4, 3> quat_perturbation_jacobian(const Quat& q_hat) {
  Mat4 L;
  core::quat_multiply(q_hat, core::quat_identity(), nullptr, &L);
  return 0.5 * L.rightCols<3>();
}

/// A 7×7 covariance over [r; q] for isotropic position and rotation-vector noise at q̂:
/// J diag(σ_r² I, σ_θ² I) Jᵀ with J = diag(I, quat_perturbation_jacobian(q̂)) (rank 6).
inline Mat7 pose_covariance(const Quat& q_hat, double sigma_position, double sigma_angle) {
  const Eigen::Matrix<double, 4, 3> B = quat_perturbation_jacobian(q_hat);
  Mat7 P = Mat7::Zero();
  P.topLeftCorner<3, 3>() = sigma_position * sigma_position * Mat3::Identity();
  P.bottomRightCorner<4, 4>() = sigma_angle * sigma_angle * B * B.transpose();
  return P;
}

/// The pose T ⊕ (δr, δθ): t + δr, q ⊗ exp(δθ) — the perturbation pose_covariance() describes.
inline core::Pose perturb_pose(const core::Pose& T, const Vec3& delta_position,
                               const Vec3& delta_angle) {
  return core::Pose{T.t + delta_position,
                    core::quat_multiply(T.q, core::quat_from_rotation_vector(delta_angle))};
}

// The 6-dof minimal pose error, its covariance and the pose NEES: eval/pose_nees.hpp.
using core::minimal_pose_covariance;
using core::minimal_pose_error;

/// NEES of the estimated pose against the truth, in the 6 minimal coordinates.
inline double pose_nees(const EkfState& state, const core::Pose& truth) {
  return eval::pose_nees(state.T_world_cam(), state.P.topLeftCorner<kPoseSize, kPoseSize>(), truth);
}

}  // namespace ekfslam::filter::test
