#include "ekfslam/report/histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ekfslam/core/error.hpp"

namespace ekfslam::report {
namespace {

TEST(Histogram, CountsValuesIntoEqualBinsAndTheRestAside) {
  const std::vector<double> values = {0.0, 0.5, 0.99, 1.0, 1.5, 2.0, 2.0, -1.0, 3.0, std::nan("")};
  const Histogram h = make_histogram(values, 0.0, 2.0, 2);
  ASSERT_EQ(h.counts.size(), 2u);
  EXPECT_EQ(h.counts[0], 3u);  // [0, 1)
  EXPECT_EQ(h.counts[1], 4u);  // [1, 2], the last bin includes hi
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.non_finite, 1u);
  EXPECT_EQ(h.total(), 9u);
  EXPECT_DOUBLE_EQ(h.bin_width(), 1.0);
}

TEST(Histogram, DensityIntegratesToTheShareInsideTheRange) {
  const std::vector<double> values = {0.1, 0.2, 0.3, 0.6, 5.0};
  const Histogram h = make_histogram(values, 0.0, 1.0, 4);
  const std::vector<double> d = h.density();
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[0], 2.0 / (5 * 0.25));  // 0.1, 0.2
  EXPECT_DOUBLE_EQ(d[1], 1.0 / (5 * 0.25));  // 0.3
  EXPECT_DOUBLE_EQ(d[2], 1.0 / (5 * 0.25));  // 0.6
  EXPECT_DOUBLE_EQ(d[3], 0.0);
  double integral = 0.0;
  for (double v : d) {
    integral += v * h.bin_width();
  }
  EXPECT_NEAR(integral, 4.0 / 5.0, 1e-12);  // one value of five is above the range
}

TEST(Histogram, NoValuesGiveZeroDensity) {
  const Histogram h = make_histogram({}, 0.0, 1.0, 3);
  EXPECT_EQ(h.total(), 0u);
  for (double v : h.density()) {
    EXPECT_EQ(v, 0.0);
  }
}

TEST(Histogram, RejectsAnEmptyRangeOrNoBins) {
  const std::vector<double> values = {1.0};
  EXPECT_THROW(make_histogram(values, 1.0, 1.0, 4), ConfigError);
  EXPECT_THROW(make_histogram(values, 0.0, INFINITY, 4), ConfigError);
  EXPECT_THROW(make_histogram(values, 0.0, 1.0, 0), ConfigError);
}

}  // namespace
}  // namespace ekfslam::report
