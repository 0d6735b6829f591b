#pragma once
// The binomial distribution's upper tail (Boost.Math).

#include <cstddef>

namespace ekfslam::core {

/// P(X ≥ k) for X ~ Binomial(n, p): 1 for k = 0, 0 for k > n. E.g. binomial_upper_tail(1, 3,
/// 0.1) = 0.271. Throws std::invalid_argument unless 0 ≤ p ≤ 1.
double binomial_upper_tail(std::size_t k, std::size_t n, double p);

}  // namespace ekfslam::core
