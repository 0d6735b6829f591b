#pragma once
// Linear plot axes: a range and tick positions at "nice" steps (1, 2 or 5 × 10^k).

#include <string>
#include <vector>

namespace ekfslam::report {

struct AxisScale {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.2;          ///< distance between ticks
  std::vector<double> ticks;  ///< the multiples of step in [lo, hi], ascending
};

/// The nice step (1, 2 or 5 × 10^k) that puts about `target_ticks` ticks over `span` > 0.
double nice_step(double span, int target_ticks);

/// An axis covering [data_lo, data_hi], widened outward to multiples of its nice step.
/// An empty span (data_lo == data_hi) becomes a unit span around the value; non-finite
/// input, or data_lo > data_hi, gives [0, 1].
AxisScale nice_axis(double data_lo, double data_hi, int target_ticks = 6);

/// An axis over exactly [lo, hi] with nice ticks inside it (nice_axis when not lo < hi).
AxisScale fixed_axis(double lo, double hi, int target_ticks = 6);

/// A tick label: `value` with as many decimals as `step` needs ("0.25", "10", "-1.5"),
/// never "-0".
std::string format_tick(double value, double step);

}  // namespace ekfslam::report
