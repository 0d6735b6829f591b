#pragma once
// The covariance of the relative pose of two poses of a chain of independent links (dead
// reckoning), from prefix sums (docs/loop_closure.md, "The chain's covariance from prefix
// sums"): what compounding the links one by one (compound_covariance, process_link.hpp)
// gives, to first order, in O(1) per pair instead of O(links between them).
//
// With the chain's poses W_k = (Q_k, p_k) in the world and link k's error (τ_k, θ_k) over
// [δt (frame k); δθ (frame k + 1)], the error of T_i_j is, in the world frame,
//   ψ = Σ_{k=i}^{j−1} b_k − [p_j]× Σ g_k,  φ = Σ g_k,  g_k = Q_{k+1} θ_k,
//   b_k = Q_k τ_k + [p_{k+1}]× g_k,
// so with U_k the covariance of u_k = (b_k, g_k) and P_n = Σ_{k<n} U_k,
//   C_i_j = B A_j (P_j − P_i) A_jᵀ Bᵀ,  A_j = [I, −[p_j]×; 0, I],  B = diag(Q_iᵀ, Q_jᵀ).

#include "ekfslam/core/pose.hpp"
#include "ekfslam/core/types.hpp"

namespace ekfslam::loop {

class ChainCovariance {
 public:
  /// A pose of the chain as a query needs it: where it is and the prefix sum up to it.
  struct Mark {
    core::Pose T_world;
    Mat6 prefix = Mat6::Zero();
  };

  /// A chain that starts at `T_world_start`.
  explicit ChainCovariance(const core::Pose& T_world_start = {});

  /// Appends the link from the last pose to `T_world_next`, whose relative pose has
  /// covariance `C` over [δt (frame of the last pose); δθ].
  void append(const core::Pose& T_world_next, const Mat6& C);

  /// The last pose, to keep for later queries.
  const Mark& last() const { return last_; }

  /// The covariance of T_i_j over [δt (frame i); δθ], from the pose marked `i` to the last.
  [[nodiscard]] Mat6 to_last(const Mark& i) const;

 private:
  Mark last_;
};

}  // namespace ekfslam::loop
