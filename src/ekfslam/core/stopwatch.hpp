#pragma once
// Milliseconds of wall time, for the per-stage timings in the run log, and of the calling
// thread's CPU time, for timings that other processes on the same cores do not inflate.

#include <time.h>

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

/// Adds the wall time of its scope to `total_ms` when it ends: one per stage of a step, so
/// that the stage's code holds no timing of its own.
class ScopedStageTimer {
 public:
  explicit ScopedStageTimer(double& total_ms) : total_ms_(total_ms), start_(now()) {}
  ~ScopedStageTimer() { total_ms_ += ms_since(start_); }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  double& total_ms_;
  TimePoint start_;
};

/// CPU time the calling thread has used so far [ms] (CLOCK_THREAD_CPUTIME_ID). Differences
/// of it measure work done on this thread only: with OpenCV on one thread, a whole step.
inline double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace ekfslam::core
