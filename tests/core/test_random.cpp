#include "ekfslam/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ekfslam::core {
namespace {

TEST(RandomSource, SameSeedSameSequenceOtherSeedOtherSequence) {
  RandomSource a(42), b(42), c(43);
  std::vector<double> va, vb, vc;
  for (int i = 0; i < 100; ++i) {
    va.push_back(a.normal());
    vb.push_back(b.normal());
    vc.push_back(c.normal());
  }
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
}

TEST(RandomSource, DrawsHaveTheirDistributionsMoments) {
  RandomSource rng(7);
  constexpr int n = 20000;
  double sum = 0, sum2 = 0, usum = 0;
  std::vector<int> counts(5, 0);
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(1.0, 2.0);
    sum += x;
    sum2 += x * x;
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
    ++counts[rng.uniform_index(5)];
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.05);  // 5 sigma of the sample mean is 0.07
  EXPECT_NEAR(var, 4.0, 0.2);
  EXPECT_NEAR(usum / n, 0.5, 0.01);
  for (int c : counts) {
    EXPECT_NEAR(c, n / 5, 300);
  }
  EXPECT_THROW(rng.uniform_index(0), std::invalid_argument);
}

TEST(SplitMix64, MatchesTheReferenceGenerator) {
  // splitmix64 seeded with 0: its first output is the finalizer of the golden-ratio step.
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ULL), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(0), 0u);
  EXPECT_NE(splitmix64(1), splitmix64(2));
}

TEST(RandomSource, SplitIsDeterministic) {
  RandomSource a(5), b(5);
  RandomSource sa = a.split();
  RandomSource sb = b.split();
  EXPECT_EQ(sa.uniform(), sb.uniform());
}

}  // namespace
}  // namespace ekfslam::core
