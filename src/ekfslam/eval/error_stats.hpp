#pragma once
// Summary statistics of a set of non-negative errors.

#include <cstddef>
#include <span>

namespace ekfslam::eval {

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;    ///< sqrt(Σ eᵢ² / n)
  double mean = 0.0;    ///< Σ eᵢ / n
  double median = 0.0;  ///< the middle value; the mean of the two middle ones for even n
  double max = 0.0;
};

/// Statistics of `errors`; all NaN (count 0) when it is empty.
ErrorStats summarize(std::span<const double> errors);

}  // namespace ekfslam::eval
