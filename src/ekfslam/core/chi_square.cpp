#include "ekfslam/core/chi_square.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ekfslam::core {

double chi_square_quantile(double lower_tail_probability, double dof) {
  if (!(lower_tail_probability > 0.0 && lower_tail_probability < 1.0)) {
    throw std::invalid_argument("chi_square_quantile: probability must be in (0, 1), got " +
                                std::to_string(lower_tail_probability));
  }
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument("chi_square_quantile: degrees of freedom must be > 0, got " +
                                std::to_string(dof));
  }
  const boost::math::chi_squared_distribution<double> chi2(dof);
  return boost::math::quantile(chi2, lower_tail_probability);
}

}  // namespace ekfslam::core
