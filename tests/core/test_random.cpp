#include "ekfslam/core/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(ZigguratNormal, SameSeedSameSequenceOtherSeedOtherSequence) {
  RandomSource a(42), b(42), c(43);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.ziggurat_normal();
    EXPECT_EQ(x, b.ziggurat_normal());
    EXPECT_NE(x, c.ziggurat_normal());
  }
}

TEST(ZigguratNormal, ABatchIsTheDrawsOfSingleCalls) {
  // Batches of several sizes (the tail and wedge draws take extra engine draws), then single
  // draws again: the same numbers as single calls all along, so the engine ends in step.
  RandomSource single(44), batched(44);
  for (const std::size_t size : {0UL, 1UL, 7UL, 352UL, 5000UL}) {
    std::vector<double> batch(size);
    batched.ziggurat_normals(batch);
    for (const double x : batch) {
      ASSERT_EQ(x, single.ziggurat_normal());
    }
    EXPECT_EQ(batched.ziggurat_normal(), single.ziggurat_normal());
  }
}

TEST(ZigguratNormal, MomentsAreTheStandardNormals) {
  RandomSource rng(11);
  constexpr int n = 1000000;
  double sum = 0, sum2 = 0, sum3 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.ziggurat_normal();
    sum += x, sum2 += x * x, sum3 += x * x * x, sum4 += x * x * x * x;
  }
  // Standard errors at n = 1e6: mean 0.001, E x² 0.0014, E x³ 0.0039, E x⁴ 0.0098; 5 of them.
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(sum2 / n, 1.0, 0.007);
  EXPECT_NEAR(sum3 / n, 0.0, 0.02);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);
}

TEST(ZigguratNormal, TailProbabilitiesAreTheStandardNormals) {
  // Beyond 3.654 the sampler switches to its tail method: both sides of that point are checked.
  RandomSource rng(12);
  constexpr int n = 4000000;
  const std::vector<double> thresholds = {0.5, 1.0, 2.0, 3.0, 3.5, 3.8, 4.5};
  std::vector<int> beyond(thresholds.size(), 0);
  int negative = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.ziggurat_normal();
    negative += x < 0.0 ? 1 : 0;
    for (std::size_t k = 0; k < thresholds.size(); ++k) {
      beyond[k] += std::abs(x) > thresholds[k] ? 1 : 0;
    }
  }
  EXPECT_NEAR(negative, n / 2, 5.0 * std::sqrt(n / 4.0));
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    const double p = std::erfc(thresholds[k] / std::sqrt(2.0));  // P(|x| > t)
    const double sd = std::sqrt(n * p * (1.0 - p));
    EXPECT_NEAR(beyond[k], n * p, 5.0 * sd + 1.0) << "|x| > " << thresholds[k];
  }
}

TEST(ZigguratNormal, DistributionPassesKolmogorovSmirnov) {
  RandomSource rng(13);
  constexpr int n = 200000;
  std::vector<double> x(n);
  for (double& v : x) {
    v = rng.ziggurat_normal(1.0, 2.0);
  }
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = 0.5 * std::erfc(-(x[i] - 1.0) / (2.0 * std::sqrt(2.0)));
    d = std::max({d, cdf - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - cdf});
  }
  EXPECT_LT(d * std::sqrt(n), 1.95);  // the 0.1 % critical value of the KS statistic
}

}  // namespace
}  // namespace ekfslam::core
