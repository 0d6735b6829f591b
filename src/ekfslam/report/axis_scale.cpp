#include "ekfslam/report/axis_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ekfslam::report {
namespace {

// Ticks closer than this fraction of a step to the range ends still count as inside.
constexpr double kTickTolerance = 1e-9;

std::vector<double> ticks_within(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - kTickTolerance);
  const double last = std::floor(hi / step + kTickTolerance);
  for (double k = first; k <= last; k += 1.0) {
    const double tick = k * step;
    ticks.push_back(std::abs(tick) < step * kTickTolerance ? 0.0 : tick);
  }
  return ticks;
}

}  // namespace

double nice_step(double span, int target_ticks) {
  const double raw = span / std::max(target_ticks, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

AxisScale nice_axis(double data_lo, double data_hi, int target_ticks) {
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi) || data_lo > data_hi) {
    return fixed_axis(0.0, 1.0, target_ticks);
  }
  if (data_lo == data_hi) {
    const double half = std::max(std::abs(data_lo) * 0.05, 0.5);
    data_lo -= half;
    data_hi += half;
  }
  const double step = nice_step(data_hi - data_lo, target_ticks);
  const double lo = std::floor(data_lo / step + kTickTolerance) * step;
  const double hi = std::ceil(data_hi / step - kTickTolerance) * step;
  return {lo, hi, step, ticks_within(lo, hi, step)};
}

AxisScale fixed_axis(double lo, double hi, int target_ticks) {
  if (!(lo < hi) || !std::isfinite(hi - lo)) {
    return nice_axis(lo, hi, target_ticks);
  }
  const double step = nice_step(hi - lo, target_ticks);
  return {lo, hi, step, ticks_within(lo, hi, step)};
}

std::string format_tick(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9);
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string label = text;
  if (label.find_first_not_of("-0.") == std::string::npos && label.front() == '-') {
    label.erase(0, 1);  // "-0.00" → "0.00"
  }
  return label;
}

}  // namespace ekfslam::report
