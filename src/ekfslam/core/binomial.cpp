#include "ekfslam/core/binomial.hpp"

#include <boost/math/distributions/binomial.hpp>
#include <stdexcept>

namespace ekfslam::core {

double binomial_upper_tail(std::size_t k, std::size_t n, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("binomial_upper_tail: p must be in [0, 1]");
  }
  if (k == 0) {
    return 1.0;
  }
  if (k > n) {
    return 0.0;
  }
  const boost::math::binomial_distribution<double> binomial(static_cast<double>(n), p);
  // P(X ≥ k) = P(X > k − 1).
  return boost::math::cdf(boost::math::complement(binomial, static_cast<double>(k - 1)));
}

}  // namespace ekfslam::core
