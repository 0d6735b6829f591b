// ekf-fr-lc end to end on one of the paper's simulated loops (sim/loop_renderer.hpp): the
// SR4000 frames of paper-indoor-6 rendered in memory (17.8 m, 590 frames, seed 0), fed to
// LoopClosingEstimator with the defaults `ekfslam run --method ekf-fr-lc` uses. The return to
// the start must be found, every accepted loop must agree with the truth, and the optimized
// trajectory must beat the filter's (ekf-fr's) by the measured margin
// (docs/loop_closure.md, "Measured").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "ekfslam/core/quaternion.hpp"
#include "ekfslam/eval/trajectory_metrics.hpp"
#include "ekfslam/loop/loop_closing_estimator.hpp"
#include "ekfslam/pipeline/pipeline_config.hpp"
#include "ekfslam/sim/loop_renderer.hpp"
#include "ekfslam/sim/scenarios.hpp"

namespace ekfslam::loop {
namespace {

TEST(SimulatedLoop, IndoorSixClosesAtTheStartAndTheOptimizedTrajectoryBeatsEkfFr) {
  sim::SimulationOptions options;  // 0.3 m/s, 10 frames/s, seed 0
  const sim::LoopRenderer renderer(sim::find_scenario("paper-indoor-6"), options);
  const io::Trajectory& truth = renderer.loop();
  const pipeline::MethodConfig config;  // the defaults `ekfslam run` uses
  LoopClosingEstimator lc(config.vro, config.ekf, LoopClosureConfig{}, truth.front().T_world_cam,
                          0);
  double optimization_ms = 0.0;  // the steps' loop_optimization stage, summed
  std::vector<std::pair<std::size_t, std::size_t>> step_loops;  // (earlier, later) per step
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const pipeline::StepResult step = lc.process(renderer.render(k));
    const auto stage_ms = [&](const char* name) {
      const auto it = std::find_if(step.ms_per_stage.begin(), step.ms_per_stage.end(),
                                   [&](const auto& s) { return s.first == name; });
      return it == step.ms_per_stage.end() ? -1.0 : it->second;
    };
    ASSERT_GE(stage_ms("loop_detection"), 0.0) << k;
    ASSERT_GE(stage_ms("loop_optimization"), 0.0) << k;
    optimization_ms += stage_ms("loop_optimization");
    for (const std::size_t earlier : step.loops_accepted) {
      step_loops.push_back({earlier, k});
    }
  }
  const LoopClosure& loop = lc.loop_closure();
  ASSERT_GT(loop.accepted_loops(), 0u);
  double solve_ms = 0.0;
  for (const PoseGraphSummary& s : loop.optimizations()) {
    solve_ms += s.solve_ms;
  }
  EXPECT_GT(solve_ms, 0.0);
  EXPECT_NEAR(optimization_ms, solve_ms, 1e-9);  // the solves, and only they
  // Each step names the loops accepted at it (what the overlay draws): the accepted candidates.
  std::vector<std::pair<std::size_t, std::size_t>> accepted;
  for (const LoopCandidate& c : lc.candidates()) {
    if (c.accepted()) {
      accepted.push_back({c.earlier_step, c.later_step});
    }
  }
  EXPECT_EQ(step_loops, accepted);
  bool closes_at_the_start = false;
  for (const LoopCandidate& c : lc.candidates()) {
    if (!c.accepted()) {
      continue;
    }
    const core::Pose T_true = core::compose(core::inverse(truth[c.earlier_step].T_world_cam),
                                            truth[c.later_step].T_world_cam);
    const double error_m = (c.T_earlier_later.t - T_true.t).norm();
    const double error_deg =
        core::rotation_angle_between(c.T_earlier_later.q, T_true.q) * 180.0 / std::numbers::pi;
    EXPECT_LT(error_m, 0.1) << c.earlier_step << "-" << c.later_step;
    EXPECT_LT(error_deg, 5.0) << c.earlier_step << "-" << c.later_step;
    closes_at_the_start = closes_at_the_start || (c.earlier_step < truth.size() / 10 &&
                                                  c.later_step > 9 * truth.size() / 10);
  }
  EXPECT_TRUE(closes_at_the_start);
  const eval::TrajectoryMetrics fr = eval::evaluate_trajectory(truth, lc.filter_trajectory());
  const eval::TrajectoryMetrics optimized =
      eval::evaluate_trajectory(truth, lc.optimized_trajectory());
  std::printf(
      "paper-indoor-6: %zu keyframes, %zu candidates, %zu accepted; ATE ekf-fr %.4f m, "
      "optimized %.4f m; end gap %.3f %% -> %.3f %% of the path\n",
      loop.keyframe_count(), lc.candidates().size(), loop.accepted_loops(), fr.ate_rmse_m,
      optimized.ate_rmse_m, fr.loop_epen_pct, optimized.loop_epen_pct);
  // Measured (2026-12-24, Release): ATE ekf-fr 0.302 m, optimized 0.044 m (0.14×); end gap
  // 5.9 % → 0.083 % of the path; 1 loop accepted, at the return to the start.
  EXPECT_LT(optimized.ate_rmse_m, 0.5 * fr.ate_rmse_m);
  EXPECT_LT(optimized.ate_rmse_m, 0.08);
  EXPECT_LT(optimized.loop_epen_pct, 0.5);  // the end-gap target
}

}  // namespace
}  // namespace ekfslam::loop
