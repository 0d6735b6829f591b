#include "ekfslam/core/binomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ekfslam::core {
namespace {

/// P(X ≥ k) summed term by term: Σ_{j ≥ k} C(n, j) p^j (1 − p)^(n − j).
double upper_tail_by_sum(std::size_t k, std::size_t n, double p) {
  double sum = 0.0;
  for (std::size_t j = k; j <= n; ++j) {
    const double log_c = std::lgamma(static_cast<double>(n) + 1.0) -
                         std::lgamma(static_cast<double>(j) + 1.0) -
                         std::lgamma(static_cast<double>(n - j) + 1.0);
    sum += std::exp(log_c + static_cast<double>(j) * std::log(p) +
                    static_cast<double>(n - j) * std::log1p(-p));
  }
  return sum;
}

TEST(Binomial, UpperTailIsTheSumOfItsTerms) {
  EXPECT_NEAR(binomial_upper_tail(1, 3, 0.1), 1.0 - 0.9 * 0.9 * 0.9, 1e-12);  // 0.271
  EXPECT_NEAR(binomial_upper_tail(2, 2, 0.1), 0.01, 1e-12);
  for (const std::size_t n : {1u, 5u, 20u, 50u}) {
    for (std::size_t k = 1; k <= n; ++k) {
      EXPECT_NEAR(binomial_upper_tail(k, n, 0.1), upper_tail_by_sum(k, n, 0.1), 1e-12)
          << k << " of " << n;
    }
  }
}

TEST(Binomial, EdgesAndBadArguments) {
  EXPECT_EQ(binomial_upper_tail(0, 7, 0.3), 1.0);
  EXPECT_EQ(binomial_upper_tail(8, 7, 0.3), 0.0);
  EXPECT_EQ(binomial_upper_tail(1, 4, 0.0), 0.0);
  EXPECT_NEAR(binomial_upper_tail(4, 4, 1.0), 1.0, 1e-15);
  EXPECT_THROW(binomial_upper_tail(1, 4, -0.1), std::invalid_argument);
  EXPECT_THROW(binomial_upper_tail(1, 4, 1.5), std::invalid_argument);
  EXPECT_THROW(binomial_upper_tail(1, 4, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::core
