#pragma once
// Chi-square quantiles and density (Boost.Math).

namespace ekfslam::core {

/// x with P(X ≤ x) = lower_tail_probability for X ~ χ²(dof).
/// E.g. chi_square_quantile(0.99, 2) = 9.2103. Throws std::invalid_argument unless
/// 0 < lower_tail_probability < 1 and dof > 0.
double chi_square_quantile(double lower_tail_probability, double dof);

/// The probability density of χ²(dof) at x (0 for x < 0). E.g. chi_square_density(x, 2) =
/// exp(−x/2) / 2; +∞ at x = 0 for dof < 2. Throws std::invalid_argument unless dof > 0 and x is not
/// NaN.
double chi_square_density(double x, double dof);

}  // namespace ekfslam::core
