// ekf-fr-lc (loop/loop_closing_estimator.hpp) through two identical rooms (sim/twin_rooms.hpp):
// the camera drives through room A and then into room B, which looks exactly like A (same
// relief, boxes, walls and textures, 3 m further on) and never returns to A. Every pair of a
// keyframe in B and its twin in A is a false loop waiting to be taken. Checked against the
// ground truth: no accepted loop contradicts the true relative pose of its two keyframes
// (0.3 m / 10°),
// and the optimized trajectory is no worse than ekf-fr's. The scene does tempt the detector:
// pairs across the rooms pass the reachability gate, are matched and verified by RANSAC, and
// only the NIS against the graph's prediction rejects them (with that gate off they are
// accepted: docs/loop_closure.md, "Two identical rooms in the simulator").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/loop/loop_closing_estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"
#include "ekfslam/sim/simulation.hpp"
#include "ekfslam/sim/tof_camera.hpp"
#include "ekfslam/sim/twin_rooms.hpp"

namespace ekfslam::loop {
namespace {

constexpr double kFalseLoopM = 0.3;     // a loop this far from the truth is false...
constexpr double kFalseLoopDeg = 10.0;  // ... or this far in rotation
// ekf-fr-lc's ATE (online and optimized) at most this above ekf-fr's. Measured on seeds 0–3
// (keyframes, 2026-12-24): no loop accepted, the ATEs equal. With the NIS gate off, seeds 0
// and 1 accept 26 and 25 false loops and the optimized ATE is 1.39 / 1.37 m against ekf-fr's
// 0.032 / 0.024 m.
constexpr double kAteSlackM = 0.01;

double angle_deg(const Quat& a, const Quat& b) {
  const double w = std::min(1.0, std::abs(core::quat_multiply(core::quat_conjugate(a), b)[0]));
  return 2.0 * std::acos(w) * 180.0 / std::numbers::pi;
}

struct TwinRoomsRun {
  sim::TwinRooms rooms;
  io::Trajectory ekf_fr;  ///< ekf-fr's poses, the online poses of ekf-fr-lc's filter
  io::Trajectory lc_online;
  io::Trajectory lc_optimized;
  std::size_t keyframes = 0;
  std::size_t processes = 0;
  std::vector<LoopCandidate> candidates;  ///< with the steps of their two keyframes
  std::size_t accepted = 0;
};

TwinRoomsRun run_twin_rooms(const pipeline::EkfSlamConfig& ekf, std::uint64_t seed) {
  TwinRoomsRun run{sim::build_twin_rooms(), {}, {}, {}, 0, 0, {}, 0};
  const sim::TofCamera camera{sim::TofCameraConfig{}};
  const pipeline::MethodConfig config;  // the defaults `ekfslam run` uses
  const core::Pose T0 = run.rooms.trajectory.front().T_world_cam;
  std::vector<io::Frame> frames;
  for (std::size_t k = 0; k < run.rooms.trajectory.size(); ++k) {
    const io::StampedPose& at = run.rooms.trajectory[k];
    core::RandomSource noise = sim::frame_noise_source(seed, k);
    frames.push_back(camera.render(run.rooms.scene, at.T_world_cam, at.timestamp, noise));
  }
  LoopClosingEstimator lc(config.vro, ekf, LoopClosureConfig{}, T0, seed);
  for (const io::Frame& frame : frames) {
    run.lc_online.push_back({frame.timestamp, lc.process(frame).T_world_cam});
  }
  run.lc_optimized = lc.optimized_trajectory();
  // Without an accepted loop ekf-fr-lc reports ekf-fr's poses bit for bit
  // (test_loop_closing_estimator.cpp): ekf-fr itself runs only when a loop was accepted,
  // which keeps the sanitizer build's run short.
  if (lc.loop_closure().accepted_loops() == 0) {
    run.ekf_fr = run.lc_online;
  } else {
    pipeline::EkfSlamEstimator ekf_fr(config.vro, ekf, T0, seed, /*with_reset=*/true);
    for (const io::Frame& frame : frames) {
      run.ekf_fr.push_back({frame.timestamp, ekf_fr.process(frame).T_world_cam});
    }
  }
  run.keyframes = lc.loop_closure().keyframe_count();
  run.processes = lc.ended_processes() + 1;
  run.candidates = lc.candidates();
  run.accepted = lc.loop_closure().accepted_loops();
  return run;
}

/// What check_against_truth found.
struct TruthCheck {
  std::size_t accepted = 0;
  std::size_t across_verified = 0;  ///< pairs across the rooms that RANSAC verified
  double worst_m = 0.0, worst_deg = 0.0;
};

/// Every accepted loop against the truth (EXPECTs), the ATE of ekf-fr-lc online and optimized
/// against ekf-fr's (EXPECTs), and a summary on stdout (docs/loop_closure.md quotes it).
TruthCheck check_against_truth(const TwinRoomsRun& run, const std::string& label) {
  const io::Trajectory& truth = run.rooms.trajectory;
  TruthCheck check;
  std::map<std::string, std::size_t> reasons, across_reasons;
  for (const LoopCandidate& c : run.candidates) {
    const core::Pose& T_e = truth[c.earlier_step].T_world_cam;
    const core::Pose& T_l = truth[c.later_step].T_world_cam;
    const bool across = run.rooms.room_of(T_e) == 0 && run.rooms.room_of(T_l) == 1;
    const std::string reason = to_string(c.outcome);
    ++reasons[reason];
    across_reasons[reason] += across ? 1 : 0;
    // RANSAC verified a rigid transform (only the NIS gate comes after it).
    const bool verified =
        c.outcome == CandidateOutcome::accepted || c.outcome == CandidateOutcome::nis;
    check.across_verified += across && verified ? 1 : 0;
    if (!c.accepted()) {
      continue;
    }
    ++check.accepted;
    const core::Pose T_true = core::compose(core::inverse(T_e), T_l);
    const double error_m = (c.T_earlier_later.t - T_true.t).norm();
    const double error_deg = angle_deg(c.T_earlier_later.q, T_true.q);
    check.worst_m = std::max(check.worst_m, error_m);
    check.worst_deg = std::max(check.worst_deg, error_deg);
    EXPECT_TRUE(error_m < kFalseLoopM && error_deg < kFalseLoopDeg)
        << label << ": false loop " << c.earlier << "-" << c.later << " (keyframes at steps "
        << c.earlier_step << ", " << c.later_step << (across ? ", across the rooms" : "")
        << "): " << error_m << " m, " << error_deg << " deg from the truth, NIS " << c.nis;
  }
  const double ate_fr = eval::evaluate_trajectory(truth, run.ekf_fr).ate_rmse_m;
  const double ate_online = eval::evaluate_trajectory(truth, run.lc_online).ate_rmse_m;
  const double ate_optimized = eval::evaluate_trajectory(truth, run.lc_optimized).ate_rmse_m;
  EXPECT_LE(ate_online, ate_fr + kAteSlackM) << label;
  EXPECT_LE(ate_optimized, ate_fr + kAteSlackM) << label;

  std::printf(
      "twin rooms, %s: %zu frames, %zu processes, %zu keyframes, %zu candidates, %zu accepted\n",
      label.c_str(), truth.size(), run.processes, run.keyframes, run.candidates.size(),
      check.accepted);
  for (const auto& [reason, n] : reasons) {
    std::printf("  %-16s %3zu (across the rooms %zu)\n", reason.c_str(), n, across_reasons[reason]);
  }
  for (const LoopCandidate& c : run.candidates) {
    if (c.outcome == CandidateOutcome::accepted || c.outcome == CandidateOutcome::nis) {
      std::printf(
          "  %2zu-%2zu (steps %3zu-%3zu) reach d2 %.2f, %2zu matches, %2zu inliers, NIS %.1f: %s\n",
          c.earlier, c.later, c.earlier_step, c.later_step, c.reach_d2, c.matches, c.inliers, c.nis,
          to_string(c.outcome));
    }
  }
  std::printf("  worst accepted loop vs truth %.3f m, %.2f deg\n", check.worst_m, check.worst_deg);
  std::printf("  ATE ekf-fr %.4f m, ekf-fr-lc online %.4f m, optimized %.4f m\n", ate_fr,
              ate_online, ate_optimized);
  return check;
}

TEST(TwinRoomsLoop, EveryPairAcrossTheRoomsIsRejectedAndNoAcceptedLoopIsFalse) {
  // The paper's fixed 1 px keypoint σ (config/paper.yaml's ekf.estimate_pixel_sigma: false):
  // ekf-fr resets every few frames (25 processes in the 171 frames), so most odometry edges
  // between keyframes cross a reset.
  pipeline::EkfSlamConfig ekf;
  ekf.keypoint_noise.enabled = false;
  for (const std::uint64_t seed : {0u, 1u}) {
    const std::string label = "fixed 1 px sigma, seed " + std::to_string(seed);
    const TwinRoomsRun run = run_twin_rooms(ekf, seed);
    ASSERT_GT(run.keyframes, 10u) << label;
    const TruthCheck check = check_against_truth(run, label);
    // The scene tempts the detector: keyframes in B are matched to their twins in A and
    // RANSAC verifies a transform; the gates must stop them.
    EXPECT_GT(check.across_verified, 0u) << label << ": the scene did not tempt the detector";
  }
}

TEST(TwinRoomsLoop, WithTheDefaultsNoFalseLoopEither) {
  // The measured keypoint σ (the default): ekf-fr resets about once in the 171 frames, one
  // long process; keyframes still give the detector pairs across the rooms.
  const TwinRoomsRun run = run_twin_rooms(pipeline::EkfSlamConfig{}, 0);
  ASSERT_GT(run.keyframes, 10u);
  const TruthCheck check = check_against_truth(run, "defaults, seed 0");
  EXPECT_GT(check.across_verified, 0u) << "the scene did not tempt the detector";
}

}  // namespace
}  // namespace ekfslam::loop
