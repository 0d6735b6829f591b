#pragma once
// The stress suite's section of table.md (stress_suite.hpp): per sequence what it stresses,
// the ATE of every method, the jumps, resets and odometry failures of vro, ekf and ekf-fr,
// and the targets checked as PASS / FAIL lines:
//   - on every sequence, ekf-fr's ATE ≤ 1.1 × vro's ("never worse than its own odometry");
//   - on every sequence, ekf-fr has no jump (eval/jump_count.hpp; mean over its runs 0);
//   - over the suite, ekf-fr's average ATE ≤ cv-rgbd's (over the sequences both ran on).

#include <string>

#include "ekfslam/benchmark/suite.hpp"

namespace ekfslam::benchmark {

/// ekf-fr's ATE may be at most this multiple of vro's on a sequence.
inline constexpr double kStressAteRatioTarget = 1.1;

[[nodiscard]] std::string stress_markdown(const SuiteReport& report);

}  // namespace ekfslam::benchmark
