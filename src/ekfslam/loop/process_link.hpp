#pragma once
// The covariances of the pose graph's odometry edges (docs/loop_closure.md), over the minimal
// coordinates [δt (frame a); δθ] of relative_pose_error.hpp. A filter process of ekf-fr gives
// every pose it estimates relative to its anchor with a covariance; the edge between two
// keyframes of one process is the relative pose of the two with the covariance of the
// increment (covariance_between), and a reset links the anchor of the process that ended to
// the next one (make_link: the reset's x̂_{k−1|k−1}, SPEC §5).

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"
#include "ekfslam/pipeline/filter_process.hpp"

namespace ekfslam::loop {

/// A relative pose T_a_b with its covariance over [δt (frame a); δθ].
struct RelativePose {
  core::Pose T_a_b;
  Mat6 covariance = Mat6::Identity();
};

/// The covariance of T_anchor_cam = T_world_anchor⁻¹ ∘ T_world_cam over [δt (anchor
/// frame); δθ] from the process's 7×7 pose block over [r, q] (the anchor taken as exact):
/// diag(R_anchorᵀ, I) · core::minimal_pose_covariance(q_cam, P) · diag(R_anchor, I).
Mat6 relative_pose_covariance(const core::Pose& T_world_anchor, const core::Pose& T_world_cam,
                              const Mat7& P_pose);

/// The link from the process that ended to the next anchor `T_world_next_anchor`; its
/// covariance is that of the process's last pose (one step past the next anchor when a
/// consistency reset reruns step k: slightly conservative), floored at `floor_sigma_t` /
/// `floor_sigma_r` and replaced by `fallback` when not finite and positive definite (a
/// restart after a broken covariance, SPEC §8).
RelativePose make_link(const pipeline::FilterProcess& ended, const core::Pose& T_world_next_anchor,
                       double floor_sigma_t = 1e-3, double floor_sigma_r = 1e-4,
                       const Mat6& fallback = Mat6::Identity());

/// First-order covariance of T_a_c = T_a_b ∘ T_b_c over the minimal coordinates
/// [δt (frame a); δθ], from independent covariances of T_a_b and T_b_c.
Mat6 compound_covariance(const core::Pose& T_a_b, const Mat6& C_ab, const core::Pose& T_b_c,
                         const Mat6& C_bc);

/// The covariance of the increment T_i_j between two poses of one process, T_a_i (covariance
/// C_ai) and T_a_j (C_aj), both relative to its anchor a: the C_ij for which
/// compound_covariance(T_a_i, C_ai, T_i_j, C_ij) = C_aj, i.e. the error of j taken as the
/// error of i carried along plus an independent increment (exact for dead reckoning; a
/// filter that re-observes its map can make the difference indefinite). Its eigenvalues
/// are clamped at zero, then floor_sigma_t² / floor_sigma_r² are added; not finite: the
/// identity (1 m², 1 rad²).
Mat6 covariance_between(const core::Pose& T_a_i, const Mat6& C_ai, const core::Pose& T_a_j,
                        const Mat6& C_aj, double floor_sigma_t = 1e-3, double floor_sigma_r = 1e-4);

/// `C` when it is finite and positive definite (a Cholesky factorization exists), else
/// `fallback`: what every edge of the pose graph gets, so that its information exists.
Mat6 usable_covariance(const Mat6& C, const Mat6& fallback = Mat6::Identity());

/// First-order covariance of T_b_a = T_a_b⁻¹ over [δt (frame b); δθ] from that of T_a_b.
Mat6 inverse_covariance(const core::Pose& T_a_b, const Mat6& C_ab);

/// T_a_c = T_a_b ∘ T_b_c with compound_covariance (the two independent).
RelativePose compose(const RelativePose& a_b, const RelativePose& b_c);
/// T_b_a with inverse_covariance.
RelativePose invert(const RelativePose& a_b);

/// Two independent measurements of one relative pose, T_a_b (information Ω_a) and T_b
/// (Ω_b), as one: Ω = Ω_a + Ω_b and T = T_a ⊕ Ω⁻¹ Ω_b δ with δ = T_b ⊖ T_a in the minimal
/// coordinates of core::minimal_pose_error (the information-weighted mean, linearized at T_a).
/// Throws InputError when Ω is not positive definite.
void fuse_measurements(core::Pose& T_a, Mat6& information_a, const core::Pose& T_b,
                       const Mat6& information_b);

}  // namespace ekfslam::loop
