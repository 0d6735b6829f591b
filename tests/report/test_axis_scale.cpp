#include "ekfslam/report/axis_scale.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ekfslam::report {
namespace {

void expect_ticks(const AxisScale& axis, const std::vector<double>& expected) {
  ASSERT_EQ(axis.ticks.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(axis.ticks[i], expected[i], 1e-12) << i;
  }
}

TEST(AxisScale, NiceStepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(10.0, 4), 2.0);  // 2.5 → 2
  EXPECT_DOUBLE_EQ(nice_step(10.0, 2), 5.0);
  EXPECT_NEAR(nice_step(0.0042, 6), 0.0005, 1e-15);  // 0.0007 → 0.0005
  EXPECT_NEAR(nice_step(0.0054, 6), 0.001, 1e-15);   // 0.0009 → 0.001
  EXPECT_DOUBLE_EQ(nice_step(800.0, 6), 100.0);      // 133 → 100
}

TEST(AxisScale, WidensTheDataRangeToWholeTicks) {
  const AxisScale a = nice_axis(0.03, 0.97, 5);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 1.0);
  EXPECT_DOUBLE_EQ(a.step, 0.2);
  expect_ticks(a, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});

  const AxisScale b = nice_axis(-1.3, 7.2, 5);
  EXPECT_DOUBLE_EQ(b.step, 2.0);
  EXPECT_DOUBLE_EQ(b.lo, -2.0);
  EXPECT_DOUBLE_EQ(b.hi, 8.0);
  expect_ticks(b, {-2.0, 0.0, 2.0, 4.0, 6.0, 8.0});
}

TEST(AxisScale, DataOnTicksIsNotWidened) {
  const AxisScale a = nice_axis(0.0, 10.0, 5);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 10.0);
}

TEST(AxisScale, ASingleValueGetsARangeAroundIt) {
  const AxisScale a = nice_axis(5.0, 5.0);
  EXPECT_LT(a.lo, 5.0);
  EXPECT_GT(a.hi, 5.0);
  EXPECT_GE(a.ticks.size(), 3u);
}

TEST(AxisScale, InvalidRangesFallBackToTheUnitRange) {
  for (const auto& [lo, hi] :
       std::vector<std::pair<double, double>>{{std::nan(""), 1.0}, {0.0, INFINITY}, {3.0, 1.0}}) {
    const AxisScale a = nice_axis(lo, hi);
    EXPECT_DOUBLE_EQ(a.lo, 0.0);
    EXPECT_DOUBLE_EQ(a.hi, 1.0);
  }
}

TEST(AxisScale, FixedAxisKeepsItsEndsAndTicksInside) {
  const AxisScale a = fixed_axis(-0.37, 1.21, 5);
  EXPECT_DOUBLE_EQ(a.lo, -0.37);
  EXPECT_DOUBLE_EQ(a.hi, 1.21);
  expect_ticks(a, {-0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2});
}

TEST(AxisScale, TickLabelsHaveTheStepsDecimals) {
  EXPECT_EQ(format_tick(0.4, 0.2), "0.4");
  EXPECT_EQ(format_tick(10.0, 2.0), "10");
  EXPECT_EQ(format_tick(0.005, 0.001), "0.005");
  EXPECT_EQ(format_tick(-1.5, 0.5), "-1.5");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");  // never "-0.0"
}

}  // namespace
}  // namespace ekfslam::report
