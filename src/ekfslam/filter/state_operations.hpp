#pragma once
// Operations on EkfState that change its size or its pose block: prediction (SPEC §4.B),
// adding features (SPEC §6), removing features, and the quaternion renormalization that
// follows an update (SPEC §4.D). Each keeps x, P and features aligned and P symmetric.

#include <cstddef>
#include <span>

#include "ekfslam/core/pose.hpp"
#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

/// EKF prediction with the pose change u = T_prev_cur and its covariance Q (7×7 over
/// [Δr; Δq]): x_s ← f(x_s, u), P_ss ← F P_ss Fᵀ + G Q Gᵀ, P_sf ← F P_sf (landmarks are
/// static, so only the pose rows and columns change; O(m)). Returns false and leaves the
/// state unchanged when u or Q is not finite.
[[nodiscard]] bool predict(EkfState& state, const core::Pose& T_prev_cur, const Mat7& Q);

/// A feature to add: its camera-frame point at the current pose, that point's measurement
/// covariance, and an opaque reference the filter stores (see FeatureInfo::descriptor_ref).
struct NewFeature {
  Vec3 p_cam = Vec3::Zero();
  Mat3 cov_pcam = Mat3::Zero();
  std::size_t descriptor_ref = 0;
};

/// Appends features initialized at the current pose (f = r + R(q) p_cam) with their full
/// cross-covariances, one resize for the whole batch:
///   P_new,new = J_pose P_ss J_poseᵀ + J_pcam Σ_pcam J_pcamᵀ,   P_new,· = J_pose P_s·
/// (features of the same batch are correlated through the pose). Each gets the next id.
void add_features(EkfState& state, std::span<const NewFeature> new_features);

/// add_features() for one feature; returns its index.
std::size_t add_feature(EkfState& state, const NewFeature& new_feature);

/// Removes the features with the given indices (any order, repeats allowed), compacting x, P
/// and features and keeping the order of the rest. Throws std::invalid_argument for an index
/// ≥ feature_count() (a caller bug).
void remove_features(EkfState& state, std::span<const std::size_t> indices);

/// q ← q / |q| with J = ∂(q/|q|)/∂q = (I − q̂q̂ᵀ)/|q| applied to P's q rows and columns
/// (P ← J_full P J_fullᵀ, O(m)). P then has the null direction q̂ in its q block. A
/// robocentric state's origin quaternion is normalized the same way.
void normalize_quaternion(EkfState& state);

/// [extension] Robocentric re-anchoring (ekf.frame: robocentric, docs/method.md): the state
/// is re-expressed in the frame of its current camera T = (R, r): every feature becomes
/// f′ = Rᵀ (f − r), the origin (ekf_state.hpp) o′ = o ⊕ T, the pose the identity, and
/// P ← J P Jᵀ with J = ∂x′/∂x (zero pose rows: the new pose is exact by definition; its
/// uncertainty moves into the features and the origin). Returns T. O(m²).
core::Pose reanchor(EkfState& state);

/// P ← (P + Pᵀ)/2 in place.
void symmetrize(MatX& P);

}  // namespace ekfslam::filter
