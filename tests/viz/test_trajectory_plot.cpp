#include "ekfslam/viz/trajectory_plot.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "ekfslam/viz/colors.hpp"

namespace ekfslam::viz {
namespace {

TEST(NiceTickStep, IsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_tick_step(10.0, 5), 2.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(3.0, 6), 0.5);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.07, 6), 0.02);
  EXPECT_DOUBLE_EQ(nice_tick_step(400.0, 4), 100.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 5), 1.0);
}

TEST(PlotArea, MapsTheWorldWindowOntoItsInnerRectangleWithYUp) {
  Bounds2 world;
  world.extend(Vec2(0.0, 0.0));
  world.extend(Vec2(4.0, 1.0));
  const PlotArea plot(cv::Rect(0, 0, 800, 600), world, true);
  const Bounds2& w = plot.window();
  // Equal scale: the window holds the data and one metre is as long on both axes.
  EXPECT_LE(w.min.x(), 0.0);
  EXPECT_GE(w.max.x(), 4.0);
  EXPECT_LE(w.min.y(), 0.0);
  EXPECT_GE(w.max.y(), 1.0);
  const cv::Rect& r = plot.inner();
  EXPECT_NEAR((w.max.x() - w.min.x()) / r.width, (w.max.y() - w.min.y()) / r.height, 1e-9);
  const cv::Point2d low = plot.to_canvas(w.min);
  const cv::Point2d high = plot.to_canvas(w.max);
  EXPECT_NEAR(low.x, r.x, 1e-9);
  EXPECT_NEAR(low.y, r.y + r.height, 1e-9);  // y up: the window's bottom at the bottom
  EXPECT_NEAR(high.x, r.x + r.width, 1e-9);
  EXPECT_NEAR(high.y, r.y, 1e-9);
}

TEST(TrajectoryPlot, DrawsEachPathInItsColourInBothViews) {
  const std::vector<LabelledPath> paths = {
      {"ground truth", {Vec3(0, 0, 0), Vec3(1, 0, 1), Vec3(2, -0.5, 1)}, kGroundTruthColor},
      {"ekf-fr", {Vec3(0, 0, 0), Vec3(1.1, 0, 0.9), Vec3(2.1, -0.4, 1.2)}, path_color(0)},
      {"vro", {Vec3(0, 0, 0), Vec3(1.3, 0.1, 0.8)}, path_color(1)}};
  for (const PlotView view : {PlotView::top_down, PlotView::side}) {
    const cv::Mat image = plot_trajectories(paths, view, {640, 480});
    ASSERT_EQ(image.size(), cv::Size(640, 480));
    for (const LabelledPath& path : paths) {
      cv::Mat mask;
      cv::inRange(image, path.color, path.color, mask);
      EXPECT_GT(cv::countNonZero(mask), 60) << path.label;
    }
  }
  EXPECT_EQ(view_coordinates(Vec3(1, 2, 3), PlotView::top_down), Vec2(1, 3));
  EXPECT_EQ(view_coordinates(Vec3(1, 2, 3), PlotView::side), Vec2(3, -2));
}

}  // namespace
}  // namespace ekfslam::viz
