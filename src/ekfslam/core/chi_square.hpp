#pragma once
// Chi-square quantiles (Boost.Math).

namespace ekfslam::core {

/// x with P(X ≤ x) = lower_tail_probability for X ~ χ²(dof).
/// E.g. chi_square_quantile(0.99, 2) = 9.2103. Throws std::invalid_argument unless
/// 0 < lower_tail_probability < 1 and dof > 0.
double chi_square_quantile(double lower_tail_probability, double dof);

}  // namespace ekfslam::core
