// ekf-fr-lc (loop/loop_closing_estimator.hpp) on the simulated wall: the filter's hook hands
// over every process that a reset ends, the graph has one node per process, and without an
// accepted loop the method is ekf-fr exactly.

#include "ekfslam/loop/loop_closing_estimator.hpp"

#include <gtest/gtest.h>

#include "ekfslam/sim/wall_scene.hpp"
#include "support/wall_dataset.hpp"

namespace ekfslam::loop {
namespace {

TEST(LoopClosingEstimator, EveryResetEndsASubmapAndWithoutLoopsItIsEkfFr) {
  const io::Trajectory truth = sim::wall_trajectory(20);
  const std::vector<io::Frame> frames = test::render_wall_frames(truth);
  // A pixel σ ten times the real one: ekf-fr resets (test_ekf_slam.cpp).
  pipeline::EkfSlamConfig ekf;
  ekf.update.pixel_sigma_px = 10.0;
  ekf.keypoint_noise.enabled = false;  // not measured: kept at 10 px
  pipeline::EkfSlamEstimator ekf_fr({}, ekf, truth.front().T_world_cam, 3, /*with_reset=*/true);
  LoopClosingEstimator lc({}, ekf, {}, truth.front().T_world_cam, 3);
  std::size_t resets = 0;
  std::vector<pipeline::StepResult> fr_steps, lc_steps;
  for (const io::Frame& frame : frames) {
    fr_steps.push_back(ekf_fr.process(frame));
    lc_steps.push_back(lc.process(frame));
    resets += lc_steps.back().filter->reset ? 1 : 0;
  }
  ASSERT_GT(resets, 0u);
  EXPECT_EQ(lc.loop_closure().graph().node_count(), resets + 1);
  EXPECT_EQ(lc.loop_closure().submaps().size(), resets);
  std::size_t keyframes = 0;
  for (const Submap& s : lc.loop_closure().submaps()) {
    keyframes += s.keyframes.size();
    EXPECT_EQ(s.p_anchor_features.size(), s.descriptors.size());
  }
  EXPECT_LT(keyframes, frames.size());  // the running process has the last ones
  const io::Trajectory optimized = lc.optimized_trajectory();
  ASSERT_EQ(optimized.size(), frames.size());
  if (lc.loop_closure().accepted_loops() == 0) {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_LT((lc_steps[k].T_world_cam.t - fr_steps[k].T_world_cam.t).norm(), 1e-12) << k;
      EXPECT_LT((optimized[k].T_world_cam.t - fr_steps[k].T_world_cam.t).norm(), 1e-9) << k;
    }
  }
}

}  // namespace
}  // namespace ekfslam::loop
