#pragma once
// Milliseconds of wall time, for the per-stage timings in the run log.

#include <chrono>

namespace ekfslam::core {

using TimePoint = std::chrono::steady_clock::time_point;

inline TimePoint now() {
  return std::chrono::steady_clock::now();
}

/// Milliseconds from `start` to now.
inline double ms_since(TimePoint start) {
  return std::chrono::duration<double, std::milli>(now() - start).count();
}

}  // namespace ekfslam::core
