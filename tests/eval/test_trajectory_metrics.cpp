#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "ekfslam/core/error.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "eval_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::eval {
namespace {

using test::make_pose;
using test::stamped;

// A 2 m square loop sampled every 0.25 s at 1 m/s: 33 poses over 8 s, 8 m long.
io::Trajectory square_loop() {
  io::Trajectory trajectory;
  for (int k = 0; k <= 32; ++k) {
    const double s = 0.25 * k;  // distance travelled
    const int side = std::min(static_cast<int>(s / 2.0), 3);
    const double u = s - 2.0 * side;
    const Vec3 corners[4] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    const Vec3 dirs[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    trajectory.push_back(stamped(s, make_pose(corners[side] + u * dirs[side])));
  }
  return trajectory;
}

TEST(EvaluateTrajectory, FillsEveryMetric) {
  const io::Trajectory gt = square_loop();
  io::Trajectory est = gt;
  for (io::StampedPose& pose : est) {
    pose.T_world_cam.t.z() += 0.01 * pose.timestamp;  // climbs 1 cm/s
    pose.timestamp += 0.004;                          // clock offset, within max_dt
  }
  const TrajectoryMetrics m = evaluate_trajectory(gt, est);
  EXPECT_EQ(m.gt_poses, 33u);
  EXPECT_EQ(m.est_poses, 33u);
  EXPECT_EQ(m.pairs, 33u);
  EXPECT_EQ(m.rpe_pairs, 29u);  // from 0 .. 7 s in 0.25 s steps
  EXPECT_NEAR(m.rpe_trans_rmse_m_per_s, 0.01, 1e-12);
  EXPECT_NEAR(m.rpe_trans_mean_m_per_s, 0.01, 1e-12);
  EXPECT_NEAR(m.rpe_rot_rmse_deg_per_s, 0.0, 1e-9);
  EXPECT_NEAR(m.endpoint_error_m, 0.08, 1e-12);
  EXPECT_NEAR(m.path_length_m, 8.0, 1e-12);
  EXPECT_NEAR(m.epen_pct, 1.0, 1e-10);
  EXPECT_NEAR(m.loop_closure_error_m, 0.08, 1e-12);
  EXPECT_GT(m.est_path_length_m, 8.0);
  // A slow climb is partly absorbed by tilting the alignment, so ATE < endpoint error.
  EXPECT_GT(m.ate_rmse_m, 0.0);
  EXPECT_LT(m.ate_max_m, m.endpoint_error_m);
  EXPECT_LE(m.ate_mean_m, m.ate_rmse_m);
  EXPECT_FALSE(m.ate_alignment_degenerate);
}

TEST(EvaluateTrajectory, TooFewPairsSaysTheTimestampsDoNotOverlap) {
  const io::Trajectory gt = square_loop();
  io::Trajectory est = gt;
  for (io::StampedPose& pose : est) {
    pose.timestamp += 1000.0;
  }
  try {
    evaluate_trajectory(gt, est);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("do not overlap"), std::string::npos) << what;
    EXPECT_NE(what.find("0.000000 .. 8.000000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("1000.000000 .. 1008.000000 s"), std::string::npos) << what;
  }
}

TEST(EvaluateTrajectory, RejectsNonFinitePoses) {
  const io::Trajectory gt = square_loop();
  io::Trajectory est = gt;
  est[3].T_world_cam.t.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(evaluate_trajectory(gt, est), InputError);
  EXPECT_THROW(evaluate_loop(est), InputError);
}

TEST(MetricsJson, HoldsEveryKeyAndNullForUndefinedValues) {
  io::Trajectory gt = square_loop();
  gt.resize(4);  // 0.75 s: no RPE segment
  const nlohmann::json j = to_json(evaluate_trajectory(gt, gt));
  for (const char* key :
       {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rpe_trans_rmse_m_per_s",
        "rpe_trans_mean_m_per_s", "rpe_rot_rmse_deg_per_s", "rpe_rot_mean_deg_per_s",
        "rpe_rot_gain", "rpe_trans_gain", "epen_pct", "endpoint_error_m", "path_length_m", "pairs",
        "rpe_pairs", "ate_alignment", "epen_length_source", "loop_epen_pct"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["pairs"], 4);
  EXPECT_EQ(j["rpe_pairs"], 0);
  EXPECT_TRUE(j["rpe_trans_rmse_m_per_s"].is_null());
  EXPECT_EQ(j["epen_length_source"], "ground_truth");
  EXPECT_EQ(j["ate_alignment"]["t"].size(), 3u);
  EXPECT_EQ(j["ate_alignment"]["q_wxyz"].size(), 4u);
  EXPECT_NEAR(j["path_length_m"].get<double>(), 0.75, 1e-12);

  const nlohmann::json loop = to_json(evaluate_loop(square_loop()));
  EXPECT_EQ(loop["epen_length_source"], "estimate");
  EXPECT_NEAR(loop["loop_epen_pct"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(loop["est_poses"], 33);
}

TEST(RealGroundTruth, AgainstItselfEveryErrorIsZero) {
  EKFSLAM_REQUIRE_SHARED_DATA(path, "7scenes_1000/groundtruth.txt");
  const io::Trajectory gt = io::read_tum_trajectory(path);
  ASSERT_EQ(gt.size(), 1000u);
  const TrajectoryMetrics m = evaluate_trajectory(gt, gt);
  EXPECT_EQ(m.pairs, 1000u);
  EXPECT_GT(m.rpe_pairs, 900u);
  EXPECT_LT(m.ate_max_m, 1e-9);
  EXPECT_LT(m.rpe_trans_rmse_m_per_s, 1e-9);
  EXPECT_LT(m.rpe_rot_rmse_deg_per_s, 1e-4);
  EXPECT_LT(m.endpoint_error_m, 1e-9);
  EXPECT_GT(m.path_length_m, 1.0);
}

TEST(RealGroundTruth, PerturbedCopiesGiveTheirKnownErrors) {
  EKFSLAM_REQUIRE_SHARED_DATA(path, "7scenes_1000/groundtruth.txt");
  const io::Trajectory gt = io::read_tum_trajectory(path);

  // Seen from another world frame, with 5 ms of clock offset: still all zero.
  io::Trajectory moved = test::transformed(make_pose({1, -2, 0.5}, {0.1, 0.7, -0.3}), gt);
  for (io::StampedPose& pose : moved) {
    pose.timestamp += 0.005;
  }
  const TrajectoryMetrics rigid = evaluate_trajectory(gt, moved);
  EXPECT_EQ(rigid.pairs, 1000u);
  EXPECT_LT(rigid.ate_max_m, 1e-9);
  EXPECT_LT(rigid.rpe_trans_rmse_m_per_s, 1e-9);
  EXPECT_LT(rigid.rpe_rot_rmse_deg_per_s, 1e-4);
  EXPECT_LT(rigid.endpoint_error_m, 1e-9);

  // A world-frame drift v·(t − t₀): RPE |v| per second exactly (E = (I, R_jᵀ v Δt)),
  // endpoint error |v|·duration.
  const Vec3 v(0.006, -0.008, 0.0);  // |v| = 0.01 m/s
  io::Trajectory drifting = gt;
  for (io::StampedPose& pose : drifting) {
    pose.T_world_cam.t += v * (pose.timestamp - gt.front().timestamp);
  }
  const TrajectoryMetrics drift = evaluate_trajectory(gt, drifting);
  const double duration = gt.back().timestamp - gt.front().timestamp;
  EXPECT_NEAR(drift.rpe_trans_rmse_m_per_s, 0.01, 1e-9);
  EXPECT_NEAR(drift.rpe_trans_mean_m_per_s, 0.01, 1e-9);
  EXPECT_LT(drift.rpe_rot_rmse_deg_per_s, 1e-4);
  EXPECT_NEAR(drift.endpoint_error_m, 0.01 * duration, 1e-9);
  EXPECT_NEAR(drift.epen_pct, 100.0 * 0.01 * duration / drift.path_length_m, 1e-9);
  EXPECT_GT(drift.ate_rmse_m, 0.0);
  EXPECT_LT(drift.ate_rmse_m, drift.endpoint_error_m);
}

}  // namespace
}  // namespace ekfslam::eval
