#pragma once
// Covariance health (SPEC §8): is P finite, symmetric and positive definite? Small
// asymmetry is repaired in place; anything else is reported for the caller to act on
// (log, reset).
//
// After normalize_quaternion() P is only positive semi-definite: its q block has the null
// direction q̂ (the norm of q is not a degree of freedom). The test therefore factorizes
// P + s · E_q̂ (E_q̂ = q̂q̂ᵀ embedded in the q block, s = trace of P's q block), which is
// positive definite exactly when P is positive definite on every other direction.

#include "ekfslam/filter/ekf_state.hpp"

namespace ekfslam::filter {

struct CovarianceHealthConfig {
  /// Largest |P_ij − P_ji| / max_i |P_ii| that symmetrization may repair.
  double max_repairable_asymmetry = 1e-6;
};

enum class CovarianceIssue {
  none,
  wrong_size,             ///< P is not (7 + 3m)² for x
  non_finite,             ///< a NaN or infinity in x or P
  asymmetric,             ///< asymmetry above the repairable limit
  not_positive_definite,  ///< Cholesky failed (see the header comment)
};

struct CovarianceHealth {
  CovarianceIssue issue = CovarianceIssue::none;
  double asymmetry = 0.0;    ///< max |P_ij − P_ji| / max_i |P_ii| as found
  bool symmetrized = false;  ///< P was made exactly symmetric
  bool ok() const { return issue == CovarianceIssue::none; }
};

/// Checks state.P, symmetrizing it when its asymmetry is small (non-zero and at most the
/// limit). Never throws. O(n³/3) for the Cholesky factorization.
CovarianceHealth check_covariance(EkfState& state, const CovarianceHealthConfig& config = {});

}  // namespace ekfslam::filter
