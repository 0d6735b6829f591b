#include <gtest/gtest.h>

#include <limits>

#include <opencv2/core.hpp>

#include "ekfslam/frontend/depth_edge.hpp"

namespace ekfslam::frontend {
namespace {

/// 20 × 10 range image: 2 m left of column 10, 3 m from it on.
cv::Mat step_range() {
  cv::Mat range(10, 20, CV_32FC1, cv::Scalar(2.0));
  range.colRange(10, 20).setTo(cv::Scalar(3.0));
  return range;
}

TEST(DepthEdge, PixelsWithinTheRadiusOfAStepAreOnTheEdge) {
  const cv::Mat range = step_range();
  EXPECT_FALSE(on_depth_edge(range, 7, 5, 2, 0.1));  // its window ends at column 9
  EXPECT_TRUE(on_depth_edge(range, 8, 5, 2, 0.1));
  EXPECT_TRUE(on_depth_edge(range, 11, 5, 2, 0.1));
  EXPECT_FALSE(on_depth_edge(range, 12, 5, 2, 0.1));  // its window starts at column 10
  EXPECT_FALSE(on_depth_edge(range, 9, 5, 0, 0.1));   // radius 0: only the pixel itself
}

TEST(DepthEdge, AStepBelowTheThresholdIsNotAnEdge) {
  const cv::Mat range = step_range();
  EXPECT_FALSE(on_depth_edge(range, 9, 5, 2, 1.0));
  EXPECT_TRUE(on_depth_edge(range, 9, 5, 2, 0.999));
}

TEST(DepthEdge, AnInvalidNeighbourMakesAnEdge) {
  for (const float invalid : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity()}) {
    cv::Mat range(10, 20, CV_32FC1, cv::Scalar(2.0));
    range.at<float>(4, 4) = invalid;
    EXPECT_TRUE(on_depth_edge(range, 5, 5, 1, 10.0)) << invalid;
    EXPECT_FALSE(on_depth_edge(range, 7, 5, 1, 10.0)) << invalid;
  }
}

TEST(DepthEdge, TheWindowIsClippedAtTheImageBorder) {
  const cv::Mat range = step_range();
  EXPECT_FALSE(on_depth_edge(range, 0, 0, 5, 0.1));
  EXPECT_FALSE(on_depth_edge(range, 19, 9, 5, 0.1));
  EXPECT_TRUE(on_depth_edge(range, 19, 9, 100, 0.1));
}

}  // namespace
}  // namespace ekfslam::frontend
