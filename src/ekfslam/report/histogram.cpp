#include "ekfslam/report/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ekfslam/core/error.hpp"

namespace ekfslam::report {

std::size_t Histogram::total() const {
  return std::accumulate(counts.begin(), counts.end(), below + above);
}

std::vector<double> Histogram::density() const {
  std::vector<double> out(counts.size(), 0.0);
  const double scale = static_cast<double>(total()) * bin_width();
  if (scale > 0.0) {
    for (std::size_t i = 0; i < counts.size(); ++i) {
      out[i] = static_cast<double>(counts[i]) / scale;
    }
  }
  return out;
}

Histogram make_histogram(std::span<const double> values, double lo, double hi, int bins) {
  require_config(std::isfinite(lo) && std::isfinite(hi) && lo < hi, "histogram hi - lo",
                 "a positive finite span", hi - lo);
  require_config(bins >= 1, "histogram bins", "at least 1", bins);
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  const double width = (hi - lo) / bins;
  for (const double v : values) {
    if (!std::isfinite(v)) {
      ++h.non_finite;
    } else if (v < lo) {
      ++h.below;
    } else if (v > hi) {
      ++h.above;
    } else {
      const auto bin = static_cast<std::size_t>((v - lo) / width);
      ++h.counts[std::min(bin, h.counts.size() - 1)];
    }
  }
  return h;
}

}  // namespace ekfslam::report
