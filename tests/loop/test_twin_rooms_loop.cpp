// ekf-fr-lc (loop/loop_closing_estimator.hpp) through two identical rooms (sim/twin_rooms.hpp):
// the camera drives through room A and then into room B, which looks exactly like A (same
// relief, boxes, walls and textures, 3 m further on) and never returns to A. Every pair of a
// submap in B and its twin in A is a false loop waiting to be taken. Checked against the ground
// truth: no accepted loop contradicts the true relative pose of its two anchors (0.3 m / 10°),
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
// ekf-fr-lc's ATE (online and optimized) at most this above ekf-fr's. Measured on seeds 0–3:
// within 0.3 mm (no loop accepted, or 1–3 true short loops). With the NIS gate off, seed 0
// accepts 13 false loops and the optimized ATE is 1.29 m against ekf-fr's 0.032 m.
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
  std::vector<Submap> submaps;
  std::vector<LoopCandidate> candidates;
  std::size_t accepted = 0;
  /// anchor_step[i]: the step whose pose submap i's anchor is (x̂_{k−1|k−1} of the reset that
  /// started it, or the step itself after a restart), found by its online pose.
  std::vector<std::size_t> anchor_step;
  double worst_anchor_match_m = 0.0;
};

TwinRoomsRun run_twin_rooms(const pipeline::EkfSlamConfig& ekf, std::uint64_t seed) {
  TwinRoomsRun run{sim::build_twin_rooms(), {}, {}, {}, {}, {}, 0, {}, 0.0};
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
  run.submaps = lc.loop_closure().submaps();
  run.candidates = lc.candidates();
  run.accepted = lc.loop_closure().accepted_loops();
  for (const Submap& s : run.submaps) {
    const std::size_t first = s.keyframes.empty() ? 0 : s.keyframes.front().step;
    std::size_t best = first;
    double best_m = std::numeric_limits<double>::infinity();
    for (std::size_t j = first > 0 ? first - 1 : 0; j <= first; ++j) {
      const double d = (run.ekf_fr[j].T_world_cam.t - s.T_world_anchor.t).norm();
      if (d < best_m) {
        best_m = d;
        best = j;
      }
    }
    run.anchor_step.push_back(best);
    run.worst_anchor_match_m = std::max(run.worst_anchor_match_m, best_m);
  }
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
  // Each anchor is one step's online pose (to a few cm for an odometry reset).
  EXPECT_LT(run.worst_anchor_match_m, 0.05) << label;
  TruthCheck check;
  std::map<std::string, std::size_t> reasons, across_reasons;
  for (const LoopCandidate& c : run.candidates) {
    const core::Pose& T_e = truth[run.anchor_step[c.earlier]].T_world_cam;
    const core::Pose& T_l = truth[run.anchor_step[c.later]].T_world_cam;
    const bool across = run.rooms.room_of(T_e) == 0 && run.rooms.room_of(T_l) == 1;
    ++reasons[c.reason];
    across_reasons[c.reason] += across ? 1 : 0;
    // RANSAC verified a rigid transform (only the NIS gate comes after it).
    const bool verified = c.reason == "accepted" || c.reason == "nis";
    check.across_verified += across && verified ? 1 : 0;
    if (!c.accepted) {
      continue;
    }
    ++check.accepted;
    const core::Pose T_true = core::compose(core::inverse(T_e), T_l);
    const double error_m = (c.T_earlier_later.t - T_true.t).norm();
    const double error_deg = angle_deg(c.T_earlier_later.q, T_true.q);
    check.worst_m = std::max(check.worst_m, error_m);
    check.worst_deg = std::max(check.worst_deg, error_deg);
    EXPECT_TRUE(error_m < kFalseLoopM && error_deg < kFalseLoopDeg)
        << label << ": false loop " << c.earlier << "-" << c.later << " (anchors at steps "
        << run.anchor_step[c.earlier] << ", " << run.anchor_step[c.later]
        << (across ? ", across the rooms" : "") << "): " << error_m << " m, " << error_deg
        << " deg from the truth, NIS " << c.nis;
  }
  const double ate_fr = eval::evaluate_trajectory(truth, run.ekf_fr).ate_rmse_m;
  const double ate_online = eval::evaluate_trajectory(truth, run.lc_online).ate_rmse_m;
  const double ate_optimized = eval::evaluate_trajectory(truth, run.lc_optimized).ate_rmse_m;
  EXPECT_LE(ate_online, ate_fr + kAteSlackM) << label;
  EXPECT_LE(ate_optimized, ate_fr + kAteSlackM) << label;

  std::printf("twin rooms, %s: %zu frames, %zu submaps, %zu candidates, %zu accepted\n",
              label.c_str(), truth.size(), run.submaps.size(), run.candidates.size(),
              check.accepted);
  for (const auto& [reason, n] : reasons) {
    std::printf("  %-16s %3zu (across the rooms %zu)\n", reason.c_str(), n, across_reasons[reason]);
  }
  for (const LoopCandidate& c : run.candidates) {
    if (c.reason == "accepted" || c.reason == "nis") {
      std::printf(
          "  %2zu-%2zu (steps %3zu-%3zu) reach d2 %.2f, %2zu matches, %2zu inliers, NIS %.1f: %s\n",
          c.earlier, c.later, run.anchor_step[c.earlier], run.anchor_step[c.later], c.reach_d2,
          c.matches, c.inliers, c.nis, c.reason.c_str());
    }
  }
  std::printf("  worst accepted loop vs truth %.3f m, %.2f deg\n", check.worst_m, check.worst_deg);
  std::printf("  ATE ekf-fr %.4f m, ekf-fr-lc online %.4f m, optimized %.4f m\n", ate_fr,
              ate_online, ate_optimized);
  return check;
}

TEST(TwinRoomsLoop, EveryPairAcrossTheRoomsIsRejectedAndNoAcceptedLoopIsFalse) {
  // The paper's fixed 1 px keypoint σ (config/paper.yaml's ekf.estimate_pixel_sigma: false):
  // ekf-fr resets every few frames, 25 submaps in the 171 frames, the regime in which
  // ekf-fr-lc has submaps to close.
  pipeline::EkfSlamConfig ekf;
  ekf.keypoint_noise.enabled = false;
  for (const std::uint64_t seed : {0u, 1u}) {
    const std::string label = "fixed 1 px sigma, seed " + std::to_string(seed);
    const TwinRoomsRun run = run_twin_rooms(ekf, seed);
    ASSERT_GT(run.submaps.size(), 10u) << label;
    const TruthCheck check = check_against_truth(run, label);
    // The scene tempts the detector: submaps in B are matched to their twins in A and
    // RANSAC verifies a transform (13 and 16 pairs on seeds 0 and 1); the gates must stop them.
    EXPECT_GT(check.across_verified, 0u) << label << ": the scene did not tempt the detector";
  }
}

TEST(TwinRoomsLoop, WithTheDefaultsNoFalseLoopEither) {
  // The measured keypoint σ (the default): ekf-fr resets once in the 171 frames, so there is
  // one submap and no candidate; the check holds trivially, and says so when that changes.
  const TwinRoomsRun run = run_twin_rooms(pipeline::EkfSlamConfig{}, 0);
  check_against_truth(run, "defaults, seed 0");
}

}  // namespace
}  // namespace ekfslam::loop
