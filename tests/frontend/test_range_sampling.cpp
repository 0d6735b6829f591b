// A keypoint's range at its subpixel position (frontend/range_sampling.hpp).

#include "ekfslam/frontend/range_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ekfslam::frontend {
namespace {

/// A range ramp r(u, v) = 2 + 0.05 u + 0.02 v, and sensor points (u, v, r).
struct Ramp {
  cv::Mat range = cv::Mat(20, 30, CV_32FC1);
  cv::Mat points = cv::Mat(20, 30, CV_32FC3);
  Ramp() {
    for (int v = 0; v < range.rows; ++v) {
      for (int u = 0; u < range.cols; ++u) {
        range.at<float>(v, u) = static_cast<float>(r(u, v));
        points.at<cv::Vec3f>(v, u) =
            cv::Vec3f(static_cast<float>(u), static_cast<float>(v), static_cast<float>(r(u, v)));
      }
    }
  }
  static double r(double u, double v) { return 2.0 + 0.05 * u + 0.02 * v; }
};

const RangeSamplingConfig kBilinear{RangeSampling::bilinear, 6.0};

TEST(RangeSampling, NearestReadsThePixelTheKeypointRoundsTo) {
  const Ramp ramp;
  const RangeSample s = sample_range(ramp.range, {}, Vec2(10.3, 7.6), 10, 8, 0.01, {});
  EXPECT_FALSE(s.interpolated);
  EXPECT_FLOAT_EQ(s.range, Ramp::r(10, 8));
  EXPECT_FALSE(s.sensor_point);
}

TEST(RangeSampling, BilinearIsExactOnARampForRangesAndSensorPoints) {
  const Ramp ramp;
  const Vec2 pixel(10.3, 7.6);
  // The four ranges span 0.07 m: within 6 σ for σ = 2 cm.
  const RangeSample s = sample_range(ramp.range, ramp.points, pixel, 10, 8, 0.02, kBilinear);
  EXPECT_TRUE(s.interpolated);
  EXPECT_NEAR(s.range, Ramp::r(10.3, 7.6), 1e-5);
  ASSERT_TRUE(s.sensor_point);
  EXPECT_LT((*s.sensor_point - Vec3(10.3, 7.6, Ramp::r(10.3, 7.6))).norm(), 1e-5);
  // At a pixel centre it is that pixel's value.
  EXPECT_NEAR(sample_range(ramp.range, {}, Vec2(4, 5), 4, 5, 0.02, kBilinear).range, Ramp::r(4, 5),
              1e-6);
}

TEST(RangeSampling, FallsBackToTheNearestPixelAcrossAnEdgeAnInvalidPixelOrTheBorder) {
  Ramp ramp;
  const Vec2 pixel(10.3, 7.6);          // rounds to (10, 8); the four are (10..11, 7..8)
  ramp.range.at<float>(7, 11) += 1.0f;  // a step of 1 m, far above 6 σ = 12 cm
  RangeSample s = sample_range(ramp.range, {}, pixel, 10, 8, 0.02, kBilinear);
  EXPECT_FALSE(s.interpolated);
  EXPECT_FLOAT_EQ(s.range, Ramp::r(10, 8));
  // With σ_range 0.2 m the same step is within the spread: interpolated.
  EXPECT_TRUE(sample_range(ramp.range, {}, pixel, 10, 8, 0.2, kBilinear).interpolated);
  ramp.range.at<float>(7, 11) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(sample_range(ramp.range, {}, pixel, 10, 8, 0.2, kBilinear).interpolated);
  const Ramp clean;
  s = sample_range(clean.range, {}, Vec2(29.2, 3.0), 29, 3, 0.02, kBilinear);  // last column
  EXPECT_FALSE(s.interpolated);
  EXPECT_FLOAT_EQ(s.range, Ramp::r(29, 3));
  // An invalid sensor point among the four also falls back.
  Ramp bad_point;
  bad_point.points.at<cv::Vec3f>(8, 11) = cv::Vec3f(0.0f, 0.0f, -1.0f);
  EXPECT_FALSE(
      sample_range(bad_point.range, bad_point.points, pixel, 10, 8, 0.02, kBilinear).interpolated);
  // The ramp's own spread (0.07 m) is an edge for σ = 1 cm (6 σ = 6 cm).
  EXPECT_FALSE(sample_range(clean.range, {}, pixel, 10, 8, 0.01, kBilinear).interpolated);
}

}  // namespace
}  // namespace ekfslam::frontend
