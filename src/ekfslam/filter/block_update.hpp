#pragma once
// The block-wise Kalman update shared by the pixel update (ekf_update.hpp) and the range
// update (range_update.hpp). An observation's H is non-zero only in the pose columns and in
// its feature's three columns, so every product with H is taken block by block, never with a
// dense H. Rows is the dimension of one observation (2 for a pixel, 1 for a range).

#include <Eigen/Cholesky>
#include <span>
#include <stdexcept>
#include <string>

#include "ekfslam/filter/ekf_state.hpp"
#include "ekfslam/filter/state_operations.hpp"

namespace ekfslam::filter {

/// Throws std::invalid_argument naming `where` when i is not a feature of the state.
inline void check_feature_index(const EkfState& state, std::size_t i, const char* where) {
  if (i >= state.feature_count()) {
    throw std::invalid_argument(std::string(where) + ": feature index " + std::to_string(i) +
                                " out of range (" + std::to_string(state.feature_count()) +
                                " features)");
  }
}

/// One observation's blocks of H: ∂h/∂[r; q] and ∂h/∂f_i, f_i at x.segment<3>(column).
template <int Rows>
struct ObservationBlock {
  Eigen::Matrix<double, Rows, kPoseSize> H_pose;
  Eigen::Matrix<double, Rows, kFeatureSize> H_feature;
  Eigen::Index column = 0;
};

/// H P Hᵀ of one observation (Rows × Rows, symmetrized) from the pose block, the feature's
/// block and their cross-covariance only: O(1) in the map size. S = this + R.
template <int Rows>
Eigen::Matrix<double, Rows, Rows> observation_covariance(const MatX& P,
                                                         const ObservationBlock<Rows>& b) {
  const Mat7 P_ss = P.topLeftCorner<kPoseSize, kPoseSize>();
  const Mat73 P_sf = P.block<kPoseSize, kFeatureSize>(0, b.column);
  const Mat3 P_ff = P.block<kFeatureSize, kFeatureSize>(b.column, b.column);
  const Eigen::Matrix<double, Rows, Rows> cross = b.H_pose * P_sf * b.H_feature.transpose();
  const Eigen::Matrix<double, Rows, Rows> HPHt = b.H_pose * P_ss * b.H_pose.transpose() + cross +
                                                 cross.transpose() +
                                                 b.H_feature * P_ff * b.H_feature.transpose();
  return 0.5 * (HPHt + HPHt.transpose());
}

/// A Hᵀ (n × Rows·k) for a symmetric n × n A (the covariance).
template <int Rows>
MatX times_H_transpose(const MatX& A, std::span<const ObservationBlock<Rows>> blocks) {
  MatX AHt(A.rows(), Rows * static_cast<Eigen::Index>(blocks.size()));
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    const ObservationBlock<Rows>& b = blocks[j];
    AHt.template middleCols<Rows>(Rows * static_cast<Eigen::Index>(j)).noalias() =
        A.leftCols<kPoseSize>() * b.H_pose.transpose() +
        A.middleCols<kFeatureSize>(b.column) * b.H_feature.transpose();
  }
  return AHt;
}

/// H M for M = P Hᵀ: H P Hᵀ (Rows·k square).
template <int Rows>
MatX H_times(std::span<const ObservationBlock<Rows>> blocks, const MatX& M) {
  MatX HM(Rows * static_cast<Eigen::Index>(blocks.size()), M.cols());
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    const ObservationBlock<Rows>& b = blocks[j];
    HM.template middleRows<Rows>(Rows * static_cast<Eigen::Index>(j)).noalias() =
        b.H_pose * M.topRows<kPoseSize>() + b.H_feature * M.middleRows<kFeatureSize>(b.column);
  }
  return HM;
}

/// x ← x + K ν, P ← (I − KH) P (I − KH)ᵀ + K R Kᵀ (Joseph form, block-wise), symmetrized,
/// then the quaternion renormalized; K = M S⁻¹ from M = P Hᵀ and the factorized
/// S = H M + R, R = diag(R_diagonal). Returns false, leaving the state unchanged, when the
/// result is not finite.
template <int Rows>
bool joseph_update(EkfState& state, std::span<const ObservationBlock<Rows>> blocks,
                   const VecX& innovation, const VecX& R_diagonal, const MatX& M,
                   const Eigen::LLT<MatX>& S_llt) {
  const MatX K = S_llt.solve(M.transpose()).transpose();  // K = M S⁻¹
  VecX x = state.x + K * innovation;
  // B = (I − KH) P = P − K Mᵀ; C = B Hᵀ; P ← B (I − KH)ᵀ + K R Kᵀ = B − (C − K R) Kᵀ.
  MatX P = state.P;
  P.noalias() -= K * M.transpose();
  MatX C = times_H_transpose<Rows>(P, blocks);
  C -= K * R_diagonal.asDiagonal();
  P.noalias() -= C * K.transpose();
  symmetrize(P);
  if (!x.allFinite() || !P.allFinite()) {
    return false;
  }
  state.x.swap(x);
  state.P.swap(P);
  normalize_quaternion(state);
  return true;
}

}  // namespace ekfslam::filter
