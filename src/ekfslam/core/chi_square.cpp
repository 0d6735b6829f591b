#include "ekfslam/core/chi_square.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ekfslam::core {
namespace {

boost::math::chi_squared_distribution<double> chi_squared(double dof, const char* caller) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument(std::string(caller) + ": degrees of freedom must be > 0, got " +
                                std::to_string(dof));
  }
  return boost::math::chi_squared_distribution<double>(dof);
}

}  // namespace

double chi_square_quantile(double lower_tail_probability, double dof) {
  if (!(lower_tail_probability > 0.0 && lower_tail_probability < 1.0)) {
    throw std::invalid_argument("chi_square_quantile: probability must be in (0, 1), got " +
                                std::to_string(lower_tail_probability));
  }
  return boost::math::quantile(chi_squared(dof, "chi_square_quantile"), lower_tail_probability);
}

double chi_square_density(double x, double dof) {
  const auto chi2 = chi_squared(dof, "chi_square_density");
  if (std::isnan(x)) {
    throw std::invalid_argument("chi_square_density: x is NaN");
  }
  if (x < 0.0 || std::isinf(x)) {
    return 0.0;
  }
  if (x == 0.0 && dof < 2.0) {
    return std::numeric_limits<double>::infinity();  // the density's pole at 0
  }
  return boost::math::pdf(chi2, x);
}

}  // namespace ekfslam::core
