#include "ekfslam/core/chi_square.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ekfslam::core {
namespace {

TEST(ChiSquare, MatchesTheValuesTheSpecQuotes) {
  EXPECT_NEAR(chi_square_quantile(0.99, 2), 9.2103, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.95, 2), 5.9915, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.05, 2), 0.1026, 1e-4);
  // SPEC §5 exact bounds for p = 5 and p = 10: chi2_2p(0.05)/p and chi2_2p(0.95)/p
  EXPECT_NEAR(chi_square_quantile(0.05, 10) / 5, 0.788, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.95, 10) / 5, 3.661, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.05, 20) / 10, 1.085, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.95, 20) / 10, 3.141, 1e-3);
}

TEST(ChiSquare, TwoDofIsTheExponentialQuantile) {
  for (double p : {0.1, 0.5, 0.9}) {
    EXPECT_NEAR(chi_square_quantile(p, 2), -2.0 * std::log(1.0 - p), 1e-10);
  }
}

TEST(ChiSquare, RejectsInvalidArguments) {
  EXPECT_THROW(chi_square_quantile(0.0, 2), std::invalid_argument);
  EXPECT_THROW(chi_square_quantile(1.0, 2), std::invalid_argument);
  EXPECT_THROW(chi_square_quantile(0.5, 0), std::invalid_argument);
  EXPECT_THROW(chi_square_quantile(std::nan(""), 2), std::invalid_argument);
}

TEST(ChiSquare, TwoDofDensityIsHalfTheExponential) {
  for (double x : {0.0, 0.5, 2.0, 9.21}) {
    EXPECT_NEAR(chi_square_density(x, 2), 0.5 * std::exp(-x / 2), 1e-12) << x;
  }
  EXPECT_EQ(chi_square_density(-1.0, 2), 0.0);
}

TEST(ChiSquare, DensityIntegratesToTheQuantilesProbability) {
  // Trapezoidal integral of the density up to the 0.95 quantile.
  for (double dof : {2.0, 4.0, 10.0}) {
    const double x95 = chi_square_quantile(0.95, dof);
    const int n = 20000;
    double integral = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = x95 * i / n;
      const double b = x95 * (i + 1) / n;
      integral += 0.5 * (chi_square_density(a, dof) + chi_square_density(b, dof)) * (b - a);
    }
    EXPECT_NEAR(integral, 0.95, 1e-4) << "dof " << dof;
  }
}

TEST(ChiSquare, DensityRejectsInvalidArguments) {
  EXPECT_THROW(chi_square_density(1.0, 0), std::invalid_argument);
  EXPECT_THROW(chi_square_density(std::nan(""), 2), std::invalid_argument);
}

}  // namespace
}  // namespace ekfslam::core
