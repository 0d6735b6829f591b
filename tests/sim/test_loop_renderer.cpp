// Frames of a loop rendered in memory: the loop's poses, then lap after lap, and noise
// fixed by the frame's index.

#include "ekfslam/sim/loop_renderer.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace ekfslam::sim {
namespace {

bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(LoopRenderer, DrivesTheLoopLapAfterLapWithTimestampsGoingOn) {
  SimulationOptions options;
  options.speed_mps = 3.0;  // a short loop: ~55 frames a lap
  const LoopRenderer renderer(find_scenario("paper-indoor-7"), options);
  const io::Trajectory& loop = renderer.loop();
  ASSERT_GT(loop.size(), 10u);
  const std::size_t lap = loop.size() - 1;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    EXPECT_EQ(renderer.pose(k).timestamp, loop[k].timestamp);
    EXPECT_LT((renderer.pose(k).T_world_cam.t - loop[k].T_world_cam.t).norm(), 1e-12);
  }
  for (std::size_t k : {lap + 1, 2 * lap + 7, 5 * lap + lap / 2}) {
    EXPECT_NEAR(renderer.pose(k).timestamp, static_cast<double>(k) / options.fps, 1e-9);
    EXPECT_LT((renderer.pose(k).T_world_cam.t - loop[k % lap].T_world_cam.t).norm(), 1e-12);
  }
  for (std::size_t k = 1; k < 3 * lap; ++k) {
    EXPECT_GT(renderer.pose(k).timestamp, renderer.pose(k - 1).timestamp);
  }
}

TEST(LoopRenderer, AFrameIsTheSameWhateverWasRenderedBeforeAndALapLaterOnlyTheNoiseDiffers) {
  SimulationOptions options;
  options.speed_mps = 3.0;
  options.seed = 4;
  const LoopRenderer renderer(find_scenario("paper-indoor-7"), options);
  const std::size_t lap = renderer.loop().size() - 1;
  const io::Frame first = renderer.render(3);
  renderer.render(9);
  const io::Frame again = renderer.render(3);
  EXPECT_TRUE(same_image(first.intensity, again.intensity));
  EXPECT_TRUE(same_image(first.range, again.range));
  EXPECT_EQ(first.timestamp, renderer.pose(3).timestamp);

  const io::Frame next_lap = renderer.render(lap + 3);
  EXPECT_FALSE(same_image(first.range, next_lap.range));
  cv::Mat valid = (first.range > 0) & (next_lap.range > 0);
  cv::Mat difference;
  cv::absdiff(first.range, next_lap.range, difference);
  EXPECT_LT(cv::mean(difference, valid)[0], 0.05);  // metres: the same view, other noise
}

}  // namespace
}  // namespace ekfslam::sim
