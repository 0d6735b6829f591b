#pragma once
// Counting values into equal-width bins, for histogram plots.

#include <cstddef>
#include <span>
#include <vector>

namespace ekfslam::report {

struct Histogram {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<std::size_t> counts;  ///< bin i covers [lo + i·w, lo + (i+1)·w); the last includes hi
  std::size_t below = 0;            ///< values < lo
  std::size_t above = 0;            ///< values > hi
  std::size_t non_finite = 0;       ///< NaN or ±∞ values, in no bin

  double bin_width() const { return counts.empty() ? 0.0 : (hi - lo) / counts.size(); }
  /// Every finite value (in a bin, below or above).
  std::size_t total() const;
  /// counts[i] / (total() · bin_width()): the bins as a density comparable to a pdf.
  std::vector<double> density() const;
};

/// Counts `values` into `bins` equal bins over [lo, hi]. Throws ConfigError unless
/// lo < hi (both finite) and bins ≥ 1.
Histogram make_histogram(std::span<const double> values, double lo, double hi, int bins);

}  // namespace ekfslam::report
